#!/usr/bin/env bash
# Creates the DDS Security material of a stride deployment with openssl, at deploy time: a test
# identity CA and permissions CA, one identity (key and certificate) per service, and the
# governance and permissions documents generated from the topic table and the identity table
# (stride-security-policy, from common/bus/include/stride/bus/security_policy.hpp), signed by the
# permissions CA (S/MIME). Nothing it writes is committed; private keys are mode 0600.
#
#   deploy/security/setup.sh [--out DIR] [--policy stack|bench] [--identities a,b,...]
#                            [--vendors SPEC] [--days N] [--domains MIN-MAX] [--bin DIR]
#                            [--force] [--quiet]
#
# DIR (default $STRIDE_SECURITY_DIR, else build/security):
#   identity_ca.pem  permissions_ca.pem  governance.xml  governance.p7s
#   private/identity_ca.key  private/permissions_ca.key        (keep these off the robot)
#   <identity>/key.pem  cert.pem  permissions.xml  permissions.p7s
#
# Run again on the same DIR, it keeps the CAs and existing identities, adds missing identities,
# and regenerates and re-signs governance and every permissions document (so a change of the
# tables takes effect). --force starts over with new CAs. See docs/security.md.
#
# --vendors plant=cyclone,wbc=fast,... (a bare vendor is the default of the others) is for secure
# runs that mix the vendors. Fast DDS 2.9 and Cyclone DDS 0.10 authenticate each other only when
# the Cyclone participant starts the handshake: a handshake that Fast DDS 2.9 starts carries its
# Diffie-Hellman key in an encoding Cyclone 0.10 refuses ("Failed to convert octet sequence to
# ASN1 integer"). The participant with the lower GUID starts it, and a secure participant's GUID
# begins with a hash of its certificate's subject (DDS Security 1.1, 9.3.3). So with --vendors
# each identity gets a subject (an extra OU "handshake order N") that puts every Cyclone identity's
# GUID prefix below 0xc0 and every Fast DDS identity's at or above it.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
STRIDE_LOG_TAG="security-setup"
# shellcheck source=deploy/lib/common.sh
source "$root/deploy/lib/common.sh"

# the header comment above is the help text
usage() {
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"
}

out="${STRIDE_SECURITY_DIR:-$root/build/security}"
policy="stack"
identities_csv=""
vendors_spec=""
days=365
# Cyclone DDS 0.10's access control takes domain ids up to 230 (kMaxSecureDomainId)
domains="0-230"
bin_dir="${STRIDE_BIN_DIR:-$root/build/bin}"
force=0
quiet=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) [[ $# -ge 2 && -n "$2" ]] || stride_die "--out needs a folder"; out="$2"; shift 2 ;;
    --policy) [[ $# -ge 2 ]] || stride_die "--policy needs a value"; policy="$2"; shift 2 ;;
    --identities) [[ $# -ge 2 ]] || stride_die "--identities needs a list"; identities_csv="$2"; shift 2 ;;
    --vendors) [[ $# -ge 2 ]] || stride_die "--vendors needs NAME=VENDOR,..."; vendors_spec="$2"; shift 2 ;;
    --days) [[ $# -ge 2 ]] || stride_die "--days needs a number"; days="$2"; shift 2 ;;
    --domains) [[ $# -ge 2 ]] || stride_die "--domains needs MIN-MAX"; domains="$2"; shift 2 ;;
    --bin) [[ $# -ge 2 ]] || stride_die "--bin needs a folder"; bin_dir="$2"; shift 2 ;;
    --force) force=1; shift ;;
    --quiet) quiet=1; shift ;;
    -h | --help) usage; exit 0 ;;
    *) stride_die "unknown option '$1' (see --help)" ;;
  esac
done

say() { ((quiet)) || stride_log "$*"; }

command -v openssl >/dev/null 2>&1 || stride_die "openssl is missing (Debian package openssl)"
[[ "$days" =~ ^[0-9]+$ ]] && ((days > 0)) || stride_die "--days '$days': expected a positive number"
tool="$bin_dir/stride-security-policy"
[[ -x "$tool" ]] || stride_die "'$tool' is missing (build it: cmake --build build --target stride-security-policy, or pass --bin)"

declare -a all_identities=()
mapfile -t all_identities < <("$tool" identities --policy "$policy") ||
  stride_die "stride-security-policy does not know policy '$policy'"
((${#all_identities[@]} > 0)) || stride_die "policy '$policy' has no identities"
declare -a identities=()
if [[ -n "$identities_csv" ]]; then
  stride_split_csv identities "$identities_csv"
  for name in "${identities[@]}"; do
    [[ " ${all_identities[*]} " == *" $name "* ]] ||
      stride_die "--identities: '$name' is not an identity of policy '$policy' (${all_identities[*]})"
  done
else
  identities=("${all_identities[@]}")
fi
# --vendors: the vendor each identity runs on (empty: either)
declare -A vendor_of=()
default_vendor=""
declare -a vendor_items=()
stride_split_csv vendor_items "$vendors_spec"
for item in "${vendor_items[@]}"; do
  if [[ "$item" == *=* ]]; then
    [[ " ${all_identities[*]} " == *" ${item%%=*} "* ]] ||
      stride_die "--vendors '$item': '${item%%=*}' is not an identity of policy '$policy'"
    stride_check_vendor "${item#*=}" "--vendors $item"
    vendor_of["${item%%=*}"]="${item#*=}"
  else
    stride_check_vendor "$item" "--vendors $item"
    default_vendor="$item"
  fi
done
if [[ -n "$default_vendor" ]]; then
  for name in "${all_identities[@]}"; do
    [[ -n "${vendor_of[$name]:-}" ]] || vendor_of["$name"]="$default_vendor"
  done
fi

# checks --domains before anything is written
"$tool" governance --policy "$policy" --domains "$domains" >/dev/null

umask 077
if ((force)) && [[ -d "$out" ]]; then
  # only what this script writes: the CA files, the documents and the identity folders
  rm -rf "${out:?}/private" "$out/identity_ca.pem" "$out/permissions_ca.pem" \
    "$out/governance.xml" "$out/governance.p7s"
  for name in "${all_identities[@]}"; do rm -rf "${out:?}/$name"; done
fi
mkdir -p "$out/private" || stride_die "cannot create '$out'"
chmod 700 "$out/private"

# EC P-256 keys (ECDSA-SHA256): both vendors' PKI-DH plugins accept them, and their handshakes
# are much cheaper than RSA-2048
new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; }
# a random positive 63-bit serial (bash's RANDOM is enough: uniqueness within one CA, not secrecy)
serial() { printf '0x%04x%04x%04x%04x' $((RANDOM & 0x7fff)) $RANDOM $RANDOM $RANDOM; }

# a self-signed CA; digitalSignature lets the permissions CA sign S/MIME documents
new_ca() {
  local key="$1" cert="$2" cn="$3"
  new_key "$key"
  openssl req -x509 -new -key "$key" -sha256 -days "$days" -set_serial "$(serial)" \
    -subj "/O=stride/CN=$cn" \
    -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$cert" 2>/dev/null
}

if [[ ! -f "$out/identity_ca.pem" || ! -f "$out/private/identity_ca.key" ]]; then
  new_ca "$out/private/identity_ca.key" "$out/identity_ca.pem" "stride identity CA"
  say "new identity CA $out/identity_ca.pem"
fi
if [[ ! -f "$out/permissions_ca.pem" || ! -f "$out/private/permissions_ca.key" ]]; then
  new_ca "$out/private/permissions_ca.key" "$out/permissions_ca.pem" "stride permissions CA"
  say "new permissions CA $out/permissions_ca.pem"
fi

sign() {
  openssl smime -sign -text -in "$1" -out "$2" -signer "$out/permissions_ca.pem" \
    -inkey "$out/private/permissions_ca.key" 2>/dev/null || stride_die 1 "openssl could not sign '$1'"
}
# openssl's "Nov  1 14:00:00 2026 GMT" -> 2026-11-01T14:00:00 (UTC)
iso_date() { date -u -d "$1" +%Y-%m-%dT%H:%M:%S; }

"$tool" governance --policy "$policy" --domains "$domains" >"$out/governance.xml"
sign "$out/governance.xml" "$out/governance.p7s"
chmod 644 "$out/identity_ca.pem" "$out/permissions_ca.pem" "$out/governance.xml" "$out/governance.p7s"

# issue_cert NAME SUBJECT: a certificate for NAME's key, signed by the identity CA (one openssl
# call: req -x509 -CA signs with the CA's key directly)
issue_cert() {
  local dir="$out/$1"
  openssl req -new -x509 -key "$dir/key.pem" -subj "$2" -CA "$out/identity_ca.pem" \
    -CAkey "$out/private/identity_ca.key" -set_serial "$(serial)" -days "$days" -sha256 \
    -addext "basicConstraints=critical,CA:FALSE" \
    -addext "keyUsage=critical,digitalSignature,keyAgreement" \
    -out "$dir/cert.pem" 2>/dev/null || stride_die 1 "openssl could not sign the certificate of '$1'"
}
# on_side NAME: whether NAME's certificate gives a GUID prefix on its vendor's side (0x80..0xbf
# for Cyclone DDS, 0xc0..0xff for Fast DDS); true without a vendor
on_side() {
  local vendor="${vendor_of[$1]:-}" byte
  [[ -n "$vendor" ]] || return 0
  byte="$("$tool" guid-prefix "$out/$1/cert.pem" | cut -c1-2)"
  if [[ "$vendor" == cyclone ]]; then ((16#$byte < 16#c0)); else ((16#$byte >= 16#c0)); fi
}

added=0
for name in "${identities[@]}"; do
  dir="$out/$name"
  mkdir -p "$dir"
  if [[ ! -f "$dir/key.pem" || ! -f "$dir/cert.pem" ]]; then
    new_key "$dir/key.pem"
    issue_cert "$name" "/O=stride/CN=$name"
    added=$((added + 1))
  fi
  order=0
  until on_side "$name"; do
    order=$((order + 1))
    ((order <= 64)) || stride_die 1 "no subject of '$name' puts its GUID on the ${vendor_of[$name]} side"
    issue_cert "$name" "/O=stride/OU=handshake order $order/CN=$name"
  done
  # the grant names the certificate's subject exactly as OpenSSL prints it (RFC 2253), and is
  # valid exactly as long as the certificate
  info="$(openssl x509 -in "$dir/cert.pem" -noout -subject -startdate -enddate -nameopt RFC2253)"
  subject="$(sed -n 's/^subject=//p' <<<"$info")"
  not_before="$(iso_date "$(sed -n 's/^notBefore=//p' <<<"$info")")"
  not_after="$(iso_date "$(sed -n 's/^notAfter=//p' <<<"$info")")"
  "$tool" permissions --policy "$policy" --domains "$domains" --identity "$name" \
    --subject "$subject" --not-before "$not_before" --not-after "$not_after" >"$dir/permissions.xml"
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  chmod 600 "$dir/key.pem"
  chmod 644 "$dir/cert.pem" "$dir/permissions.xml" "$dir/permissions.p7s"
  chmod 755 "$dir"
done
chmod 755 "$out"
say "policy '$policy': ${#identities[@]} identities in $out (${added} new), domains $domains, valid $days days"
