#!/bin/bash
# No identity, no command; no permission, no command. The standing stack (plant and wbc, without
# the MPC: with its plans the robot, which does not walk yet, falls after about 5 s) runs with DDS
# Security while hostile participants publish JointCommand and LocomotionPlan samples
# holding NaN (stride-security-probe rogue): every such sample a stride reader accepts is counted
# in the reader's rejected_invalid, which the plant and the wbc report in ServiceHealth (the stack
# itself never sends NaN). A monitor identity reads those counters at the end. The rogues:
#   - no certificate at all, on Fast DDS and on Cyclone DDS;
#   - a certificate and permissions from another CA (another deployment's 'wbc', its permissions
#     granting it both topics): the stack's authentication refuses the certificate;
#   - the perception identity, authenticated, whose permissions do not grant JointCommand or
#     LocomotionPlan: its own plugin refuses the writers;
#   - the perception identity with forged permissions (a grant of both topics signed by another
#     permissions CA, which the rogue trusts locally, as a modified library would): it
#     authenticates, and the stack's check of the remote permissions refuses it.
# The vendors' log lines that name each refusal are checked too, so that no rogue is stopped for
# another reason (such as the mixed-vendor handshake of docs/security.md).
# The plant's and the wbc's rejected_invalid must stay 0 and no rogue writer may ever match. The
# control runs the same stack open with the certificate-less rogues: there the counters rise.
# usage: test_security_rogue.sh BIN_DIR SOURCE_DIR
set -u
SEC_BIN="$1"
SEC_SRC="$2"
secure_domain=82 # stride/bus/test_domains.hpp: kSecurity, hostile participants
open_domain=83   # the open control
# shellcheck source=tests/security/lib.sh
source "$SEC_SRC/tests/security/lib.sh"
SEC_WORK="$(mktemp -d)"
trap 'sec_stop_launch; sec_cleanup_work' EXIT
probe="$SEC_BIN/stride-security-probe"
tool="$SEC_BIN/stride-security-policy"
mix="plant=cyclone,wbc=fast"
rogue_seconds=3

s="$SEC_WORK/sec"
"$SEC_SRC/deploy/security/setup.sh" --out "$s" --bin "$SEC_BIN" --quiet \
  --identities plant,wbc,perception,monitor --vendors "$mix,perception=fast,monitor=fast" ||
  { echo "FAIL: setup.sh"; exit 1; }
o="$SEC_WORK/other"
sec_setup "$o" wbc || { echo "FAIL: setup.sh (other CA)"; exit 1; }
# grant_both XML: the wbc's grant plus LocomotionPlan (what an attacker's own CA would sign)
grant_both() { sed -i 's|<topic>stride/joint_command</topic>|&\n            <topic>stride/locomotion_plan</topic>|' "$1"; }
grant_both "$o/wbc/permissions.xml"
openssl smime -sign -text -in "$o/wbc/permissions.xml" -out "$o/wbc/permissions.p7s" \
  -signer "$o/permissions_ca.pem" -inkey "$o/private/permissions_ca.key" || fail "could not sign the other CA's grant"

# forged: our identity CA and perception's real certificate and key, but permissions granting
# the wbc's topics to CN=perception, signed by the other deployment's permissions CA (the rogue
# trusts that CA and a governance signed by it)
f="$SEC_WORK/forged"
mkdir -p "$f/perception"
cp "$s/identity_ca.pem" "$f/identity_ca.pem"
cp "$SEC_WORK/other/permissions_ca.pem" "$f/permissions_ca.pem"
cp "$s/perception/cert.pem" "$s/perception/key.pem" "$f/perception/"
subject="$(openssl x509 -in "$s/perception/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
"$tool" permissions --identity wbc --subject "$subject" \
  --not-before 2000-01-01T00:00:00 --not-after 2099-01-01T00:00:00 >"$f/perception/permissions.xml"
grant_both "$f/perception/permissions.xml"
for doc in "$s/governance.xml:$f/governance.p7s" "$f/perception/permissions.xml:$f/perception/permissions.p7s"; do
  openssl smime -sign -text -in "${doc%%:*}" -out "${doc##*:}" -signer "$SEC_WORK/other/permissions_ca.pem" \
    -inkey "$SEC_WORK/other/private/permissions_ca.key" || fail "could not sign ${doc%%:*}"
done

# rogue NAME VENDOR DOMAIN [DIR IDENTITY]: one hostile participant for rogue_seconds, in the
# background; its JSON line goes to $SEC_WORK/rogue-NAME
declare -a rogue_pids=()
rogue() {
  local name="$1" vendor="$2" domain="$3" dir="${4:-}" identity="${5:-}"
  if [[ -n "$dir" ]]; then
    STRIDE_SECURITY_DIR="$dir" STRIDE_SECURITY_IDENTITY="$identity" timeout 30 "$probe" rogue \
      --dds "$vendor" --domain "$domain" --duration "$rogue_seconds" >"$SEC_WORK/rogue-$name" 2>&1 &
  else
    env -u STRIDE_SECURITY_DIR timeout 30 "$probe" rogue --dds "$vendor" --domain "$domain" \
      --duration "$rogue_seconds" >"$SEC_WORK/rogue-$name" 2>&1 &
  fi
  rogue_pids+=($!)
}
rogue_field() { python3 -c 'import json,sys; print(json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])[sys.argv[2]])' "$SEC_WORK/rogue-$1" "$2" 2>/dev/null; }

# stack NAME DOMAIN [--security-dir DIR]: the standing stack until sec_stop_launch; waits until the
# monitor sees the plant's and the wbc's health
stack() {
  local name="$1" domain="$2"
  shift 2
  sec_launch_bg "$name" --services plant,wbc --dds "$mix" --domain "$domain" \
    --scenario "$SEC_SRC/deploy/scenarios/stand_flat.yaml" --arg plant=--duration --arg plant=600 \
    --duration 120 "$@"
  local dir=""
  [[ "${1:-}" == --security-dir ]] && dir="$2"
  # up to 20 s each (a secure monitor's discovery takes seconds on a loaded machine); it returns
  # once 10 samples (the plant's at 2 Hz, the wbc's at 1 Hz, and their transient-local history) came
  for _ in 1 2 3; do
    sec_health "$dir" "$domain" fast 20 10 >"$SEC_WORK/$name.health0"
    if [[ -n "$(sec_field "$SEC_WORK/$name.health0" plant messages_in)" &&
      -n "$(sec_field "$SEC_WORK/$name.health0" wbc messages_in)" ]]; then
      return 0
    fi
    kill -0 "$SEC_LAUNCH_PID" 2>/dev/null || break
  done
  fail "$name: the stack did not come up: $(tail -5 "$SEC_WORK/$name.out")"
  return 1
}

# ---- the secure stack -----------------------------------------------------------------------
if stack secure "$secure_domain" --security-dir "$s"; then
  rogue_pids=()
  rogue none-fast fast "$secure_domain"
  rogue none-cyclone cyclone "$secure_domain"
  rogue otherca-fast fast "$secure_domain" "$o" wbc
  rogue otherca-cyclone cyclone "$secure_domain" "$o" wbc
  rogue perception-fast fast "$secure_domain" "$s" perception
  rogue perception-cyclone cyclone "$secure_domain" "$s" perception
  rogue forged-fast fast "$secure_domain" "$f" perception
  rogue forged-cyclone cyclone "$secure_domain" "$f" perception
  for pid in "${rogue_pids[@]}"; do wait "$pid"; done
  # the newest health of each, seen by a monitor that joins now: its discovery plus two wbc periods
  sec_health "$s" "$secure_domain" fast 5 >"$SEC_WORK/secure.health"
  sec_stop_launch
  for name in none-fast none-cyclone otherca-fast otherca-cyclone forged-fast forged-cyclone; do
    wc="$(rogue_field "$name" written_joint_command)" wp="$(rogue_field "$name" written_locomotion_plan)"
    matched="$(rogue_field "$name" matched_max)"
    echo "  rogue $name: wrote ${wc:-?} JointCommand and ${wp:-?} LocomotionPlan NaN samples, matched ${matched:-?} stride readers"
    # each rogue may publish both topics in its own eyes: both went out, nothing matched
    [[ -n "$wc" && -n "$wp" && "$wc" -gt 0 && "$wp" -gt 0 && "$matched" == 0 ]] && ok ||
      fail "rogue $name: written '$wc'/'$wp', matched '$matched': $(cat "$SEC_WORK/rogue-$name")"
  done
  for name in perception-fast perception-cyclone; do
    written="$(rogue_field "$name" written)" denied="$(rogue_field "$name" denied)"
    echo "  rogue $name: wrote ${written:-?}; denied: ${denied:0:160}..."
    # Fast DDS refuses the writer, Cyclone DDS already the topic
    [[ "$written" == 0 && "$denied" =~ could\ not\ create\ (a\ writer\ on|topic)\ \'stride/joint_command\' &&
      "$denied" =~ could\ not\ create\ (a\ writer\ on|topic)\ \'stride/locomotion_plan\' ]] && ok ||
      fail "rogue $name: written '$written', denied '$denied'"
  done
  # why: the Cyclone plant and the Cyclone rogue of the other CA refused each other's certificate
  # (the one that answers the handshake logs it); the forged permissions were refused by the
  # Cyclone plant and the Fast DDS wbc after authentication
  why() {
    local what="$1" needle="$2"
    shift 2
    grep -q -- "$needle" "$@" && ok "$what logged: $needle" || fail "$what did not log '$needle'"
  }
  why "plant or the other CA's Cyclone rogue" "Certificate not valid: error: unable to get local issuer certificate" \
    "$SEC_WORK/secure/plant.log" "$SEC_WORK/rogue-otherca-cyclone"
  why plant "permissions from plugin: Failed to parse PKCS7 SMIME document" "$SEC_WORK/secure/plant.log"
  why wbc "Error validating remote permissions" "$SEC_WORK/secure/wbc.log"
  for svc in plant wbc; do
    rejected="$(sec_field "$SEC_WORK/secure.health" "$svc" rejected_invalid)"
    messages="$(sec_field "$SEC_WORK/secure.health" "$svc" messages_in)"
    echo "  secure $svc: messages_in $messages, rejected_invalid $rejected"
    [[ "$rejected" == 0 && -n "$messages" && "$messages" -gt 0 ]] && ok ||
      fail "secure $svc received rogue samples or no health: rejected_invalid '$rejected', messages_in '$messages'"
  done
fi

# ---- the open control: the same rogues without certificates reach the plant and the wbc -------
if stack open "$open_domain"; then
  rogue_pids=()
  rogue open-fast fast "$open_domain"
  rogue open-cyclone cyclone "$open_domain"
  for pid in "${rogue_pids[@]}"; do wait "$pid"; done
  sec_health "" "$open_domain" fast 5 >"$SEC_WORK/open.health"
  sec_stop_launch
  for name in open-fast open-cyclone; do
    echo "  rogue $name (open domain): wrote $(rogue_field "$name" written), matched $(rogue_field "$name" matched_max) stride readers"
  done
  for svc in plant wbc; do
    rejected="$(sec_field "$SEC_WORK/open.health" "$svc" rejected_invalid)"
    echo "  open $svc: rejected_invalid $rejected"
    [[ -n "$rejected" && "$rejected" -gt 0 ]] && ok ||
      fail "open control: $svc rejected '$rejected' rogue samples; the detector cannot see them"
  done
fi
sec_finish
