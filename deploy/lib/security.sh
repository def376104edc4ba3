# shellcheck shell=bash
# DDS Security for deploy/launch.sh (docs/security.md). Sourced, never executed.
#
#   --secure             authentication (PKI-DH), access control (signed governance and
#                        permissions) and encryption (AES-GCM-GMAC) for every service
#   --security-dir DIR   the material deploy/security/setup.sh wrote (implies --secure); without
#                        it, --secure makes a fresh test CA and identities in LOGS/security
#   --insecure           an open domain even with $STRIDE_SECURITY_DIR set; silences the warning
#                        of an open --peers run
#
# A real multi-machine run (--peers) with --secure needs --security-dir (or $STRIDE_SECURITY_DIR):
# every machine must hold identities of one CA, made once and copied, not a CA per launcher. An
# open --peers run is allowed (the firewall recipe of docs/deploy.md uses one) but warns.
#
#   stride_security_option ARGS...     one security option: STRIDE_SECURITY_SHIFT words taken
#   stride_security_validate PEERS BINDIR SERVICE=VENDOR...   decides and checks; dies with a reason
#   stride_security_prepare LOGDIR BINDIR DRY_RUN SERVICE=VENDOR...   makes the test material
#   stride_security_env SERVICE        NAME=value lines for a service's environment
#   stride_security_note               one line for the launch log

STRIDE_SECURE=0
STRIDE_INSECURE=0
STRIDE_SECURITY_DIR_GIVEN="${STRIDE_SECURITY_DIR:-}"
STRIDE_SECURITY_USE_DIR=""
STRIDE_SECURITY_AUTO=0

# Consumes one security option: sets STRIDE_SECURITY_SHIFT to the number of words it took (0: not
# a security option). Not in a subshell: it sets the state below.
STRIDE_SECURITY_SHIFT=0
stride_security_option() {
  STRIDE_SECURITY_SHIFT=0
  case "$1" in
    --secure) STRIDE_SECURE=1; STRIDE_SECURITY_SHIFT=1 ;;
    --insecure) STRIDE_INSECURE=1; STRIDE_SECURITY_SHIFT=1 ;;
    --security-dir)
      [[ $# -ge 2 && -n "$2" ]] || stride_die "option --security-dir needs a value (see --help)"
      STRIDE_SECURE=1
      STRIDE_SECURITY_DIR_GIVEN="$2"
      STRIDE_SECURITY_SHIFT=2
      ;;
    --security-dir=*)
      STRIDE_SECURE=1
      STRIDE_SECURITY_DIR_GIVEN="${1#*=}"
      STRIDE_SECURITY_SHIFT=1
      ;;
  esac
  return 0
}

# stride_security_validate IS_PEERS BINDIR SERVICE=VENDOR...
stride_security_validate() {
  local peers="$1" bin_dir="$2" item svc
  shift 2
  if ((STRIDE_INSECURE)); then
    ((STRIDE_SECURE == 0)) || stride_die "--insecure and --secure/--security-dir exclude each other"
    # the services inherit the launcher's environment: no identity may reach them
    unset STRIDE_SECURITY_DIR STRIDE_SECURITY_IDENTITY
    STRIDE_SECURITY_DIR_GIVEN=""
    return 0
  fi
  # $STRIDE_SECURITY_DIR in the environment makes every stride process secure (stride::bus reads
  # it), so the launcher treats it as --security-dir
  [[ -n "$STRIDE_SECURITY_DIR_GIVEN" ]] && STRIDE_SECURE=1
  if ((!STRIDE_SECURE)); then
    if [[ "$peers" == 1 ]]; then
      stride_log "warning: --peers on an open DDS domain: any machine on the network can publish JointCommand and LocomotionPlan; use --security-dir DIR (docs/security.md) or --insecure to say it is meant"
    fi
    return 0
  fi
  if [[ -z "$STRIDE_SECURITY_DIR_GIVEN" ]]; then
    if [[ "$peers" == 1 ]]; then
      stride_die "--secure with --peers needs the identities of one CA on every machine: make them once with deploy/security/setup.sh --out DIR, copy DIR to each machine and pass --security-dir DIR"
    fi
    STRIDE_SECURITY_AUTO=1
    return 0
  fi
  [[ -d "$STRIDE_SECURITY_DIR_GIVEN" ]] ||
    stride_die "--security-dir: no folder '$STRIDE_SECURITY_DIR_GIVEN' (make one with deploy/security/setup.sh --out '$STRIDE_SECURITY_DIR_GIVEN')"
  STRIDE_SECURITY_USE_DIR="$(cd "$STRIDE_SECURITY_DIR_GIVEN" && pwd)"
  for item in "$@"; do
    svc="${item%%=*}"
    [[ -d "$STRIDE_SECURITY_USE_DIR/$svc" ]] ||
      stride_die "--secure: service '$svc' has no identity in '$STRIDE_SECURITY_USE_DIR' (no folder '$STRIDE_SECURITY_USE_DIR/$svc'; identities come from common/bus/include/stride/bus/security_policy.hpp through deploy/security/setup.sh)"
  done
  stride__security_check_order "$bin_dir" "$@"
}

# Fast DDS 2.9 and Cyclone DDS 0.10 authenticate each other only when Cyclone starts the handshake,
# i.e. when the Cyclone participant's GUID (which begins with a hash of its certificate's subject)
# is the lower one; deploy/security/setup.sh --vendors issues identities in that order. A mixed run
# whose identities are not in that order would never authenticate: refuse it with the fix.
stride__security_check_order() {
  local bin_dir="$1" tool a b
  shift
  tool="$bin_dir/stride-security-policy"
  local -A prefix=() vendor=()
  for a in "$@"; do vendor["${a%%=*}"]="${a#*=}"; done
  [[ " ${vendor[*]} " == *" fast "* && " ${vendor[*]} " == *" cyclone "* ]] || return 0
  [[ -x "$tool" ]] || stride_die "--secure: '$tool' is missing (build it)"
  for a in "${!vendor[@]}"; do
    prefix["$a"]="$("$tool" guid-prefix "$STRIDE_SECURITY_USE_DIR/$a/cert.pem" | cut -d' ' -f1)" ||
      stride_die "--secure: cannot read the certificate of '$a'"
  done
  local spec
  spec="$(for a in "${!vendor[@]}"; do printf '%s=%s,' "$a" "${vendor[$a]}"; done)"
  for a in "${!vendor[@]}"; do
    [[ "${vendor[$a]}" == fast ]] || continue
    for b in "${!vendor[@]}"; do
      [[ "${vendor[$b]}" == cyclone ]] || continue
      if [[ ! "${prefix[$a]}" > "${prefix[$b]}" ]]; then
        stride_die "--secure: $a (fast) would start the DDS Security handshake with $b (cyclone), which fails with these versions (Cyclone DDS 0.10 cannot read Fast DDS 2.9's Diffie-Hellman key: 'Failed to convert octet sequence to ASN1 integer'); issue the identities for this placement: deploy/security/setup.sh --out '$STRIDE_SECURITY_USE_DIR' --vendors ${spec%,} (or run every service on one vendor)"
      fi
    done
  done
}

# stride_security_prepare LOGDIR BINDIR DRY_RUN SERVICE=VENDOR...: the test CA of an --secure run
# without --security-dir, in LOGDIR/security, with the identities of the services being started
# (in the handshake order their vendors need).
stride_security_prepare() {
  local log_dir="$1" bin_dir="$2" dry_run="$3" item
  shift 3
  ((STRIDE_SECURE && STRIDE_SECURITY_AUTO)) || return 0
  STRIDE_SECURITY_USE_DIR="$log_dir/security"
  ((dry_run)) && return 0
  local root names="" vendors=""
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
  for item in "$@"; do
    names+="${item%%=*},"
    vendors+="$item,"
  done
  "$root/deploy/security/setup.sh" --out "$STRIDE_SECURITY_USE_DIR" --bin "$bin_dir" \
    --identities "${names%,}" --vendors "${vendors%,}" --quiet ||
    stride_die 1 "--secure: could not make the test identities in '$STRIDE_SECURITY_USE_DIR' (deploy/security/setup.sh failed above)"
}

stride_security_env() {
  ((STRIDE_SECURE)) || return 0
  printf 'STRIDE_SECURITY_DIR=%s\n' "$STRIDE_SECURITY_USE_DIR"
  printf 'STRIDE_SECURITY_IDENTITY=%s\n' "$1"
}

stride_security_note() {
  if ((STRIDE_SECURE)); then
    printf 'DDS Security on (PKI-DH, signed permissions, AES-GCM-GMAC): %s%s' \
      "$STRIDE_SECURITY_USE_DIR" "$( ((STRIDE_SECURITY_AUTO)) && echo " (a test CA made for this run)")"
  else
    printf 'DDS Security off (open domain)'
  fi
}
