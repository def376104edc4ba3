#!/bin/bash
# deploy/security/setup.sh and the identity check of stride::bus (docs/security.md):
#  - the material: two CAs, one identity per table entry, signed governance and permissions that
#    openssl verifies, private keys mode 0600, the grants of the identity table;
#  - a re-run keeps the CAs and identities, --force replaces them;
#  - a process with a missing or invalid identity stops at start with one line naming the file
#    (stride-topic on both vendors, and the real stride-plant, stride-wbc and stride-mpc);
#  - deploy/launch.sh --secure refuses a service without an identity before starting anything.
# usage: test_security_setup.sh BIN_DIR SOURCE_DIR
set -u
bin="$1"
src="$2"
domain=80 # stride/bus/test_domains.hpp: kSecurity, bad identities
setup="$src/deploy/security/setup.sh"
failures=0
checks=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { checks=$((checks + 1)); [[ -z "${1:-}" ]] || echo "  ok: $*"; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
s="$work/sec"

# ---- the material -------------------------------------------------------------------------------
t0=$(date +%s.%N)
if ! "$setup" --out "$s" --bin "$bin" --quiet; then
  echo "FAIL: setup.sh failed"
  exit 1
fi
t1=$(date +%s.%N)
echo "setup.sh: $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') s for $(ls -d "$s"/*/cert.pem | wc -l) identities"
mapfile -t identities < <("$bin/stride-security-policy" identities)
for id in "${identities[@]}"; do
  for f in cert.pem key.pem permissions.xml permissions.p7s; do
    [[ -s "$s/$id/$f" ]] && ok || fail "no $s/$id/$f"
  done
  [[ "$(stat -c %a "$s/$id/key.pem")" == 600 ]] && ok || fail "$id/key.pem is mode $(stat -c %a "$s/$id/key.pem"), not 600"
  openssl verify -CAfile "$s/identity_ca.pem" "$s/$id/cert.pem" >/dev/null 2>&1 && ok ||
    fail "$id/cert.pem does not verify against the identity CA"
  openssl smime -verify -in "$s/$id/permissions.p7s" -CAfile "$s/permissions_ca.pem" -out /dev/null 2>/dev/null && ok ||
    fail "$id/permissions.p7s does not verify against the permissions CA"
  grep -q "<subject_name>CN=$id,O=stride</subject_name>" "$s/$id/permissions.xml" && ok ||
    fail "$id/permissions.xml does not grant CN=$id,O=stride"
done
openssl smime -verify -in "$s/governance.p7s" -CAfile "$s/permissions_ca.pem" -out /dev/null 2>/dev/null && ok ||
  fail "governance.p7s does not verify against the permissions CA"
# the other CA must not verify it (the test can fail)
"$setup" --out "$work/other" --bin "$bin" --quiet --identities plant,perception
openssl smime -verify -in "$s/governance.p7s" -CAfile "$work/other/permissions_ca.pem" -out /dev/null 2>/dev/null &&
  fail "governance.p7s verifies against another CA" || ok
[[ "$(stat -c %a "$s/private/identity_ca.key")" == 600 ]] && ok || fail "the identity CA key is not mode 600"

# the three streams are encrypted, every other topic signed, no unauthenticated participant
g="$s/governance.xml"
for t in stride/robot_state stride/joint_command stride/locomotion_plan; do
  grep -A7 "<topic_expression>$t</topic_expression>" "$g" | grep -q "<data_protection_kind>ENCRYPT" && ok ||
    fail "governance does not encrypt $t"
done
grep -A7 "<topic_expression>\*</topic_expression>" "$g" | grep -q "<metadata_protection_kind>SIGN" && ok ||
  fail "governance does not sign the other topics"
grep -q "<allow_unauthenticated_participants>false" "$g" && ok || fail "governance allows unauthenticated participants"

# grants follow the identity table: the plant publishes state, not commands; only the wbc
# publishes JointCommand; the monitor publishes nothing
publishes() { sed -n '/<publish>/,/<\/publish>/p' "$s/$1/permissions.xml" | grep -c "<topic>$2</topic>"; }
subscribes() { sed -n '/<subscribe>/,/<\/subscribe>/p' "$s/$1/permissions.xml" | grep -c "<topic>$2</topic>"; }
[[ $(publishes plant stride/robot_state) == 1 && $(publishes plant stride/joint_command) == 0 ]] && ok ||
  fail "plant grants: robot_state $(publishes plant stride/robot_state), joint_command $(publishes plant stride/joint_command)"
[[ $(subscribes plant stride/joint_command) == 1 ]] && ok || fail "plant may not read JointCommand"
for id in "${identities[@]}"; do
  n=$(publishes "$id" stride/joint_command)
  if [[ "$id" == wbc ]]; then [[ $n == 1 ]] && ok || fail "wbc may not publish JointCommand"; else [[ $n == 0 ]] && ok || fail "$id may publish JointCommand"; fi
  n=$(publishes "$id" stride/locomotion_plan)
  # the planners: the MPC and the two baselines
  if [[ "$id" == mpc || "$id" == wmg || "$id" == hlip ]]; then
    [[ $n == 1 ]] && ok || fail "$id may not publish LocomotionPlan"
  else
    [[ $n == 0 ]] && ok || fail "$id may publish LocomotionPlan"
  fi
done
grep -q "<publish>" "$s/monitor/permissions.xml" && fail "the monitor may publish" || ok
grep -q "<default>DENY</default>" "$s/perception/permissions.xml" && ok || fail "perception's default is not DENY"

# a re-run keeps the CAs and identities; --force makes new ones
fp() { openssl x509 -in "$1" -noout -fingerprint -sha256; }
ca_before="$(fp "$s/identity_ca.pem")" plant_before="$(fp "$s/plant/cert.pem")"
"$setup" --out "$s" --bin "$bin" --quiet
[[ "$(fp "$s/identity_ca.pem")" == "$ca_before" && "$(fp "$s/plant/cert.pem")" == "$plant_before" ]] && ok ||
  fail "a re-run replaced the CA or the plant's certificate"
"$setup" --out "$work/forced" --bin "$bin" --quiet --identities plant
cp -r "$work/forced" "$work/forced2"
"$setup" --out "$work/forced2" --bin "$bin" --quiet --identities plant --force
[[ "$(fp "$work/forced/identity_ca.pem")" != "$(fp "$work/forced2/identity_ca.pem")" ]] && ok ||
  fail "--force kept the CA"

# setup.sh's own errors
err="$("$setup" --out "$work/x" --bin "$bin" --identities plant,nobody 2>&1)" && fail "setup.sh accepted identity 'nobody'" ||
  { grep -q "'nobody' is not an identity" <<<"$err" && ok || fail "setup.sh: $err"; }
err="$("$setup" --out "$work/x" --bin "$work" 2>&1)" && fail "setup.sh ran without stride-security-policy" ||
  { grep -q "stride-security-policy' is missing" <<<"$err" && ok || fail "setup.sh: $err"; }

# ---- a process with a bad identity stops with one line naming the file --------------------------
# expect_fail NEEDLE ENV... -- CMD...: non-zero exit, and one stderr line that names NEEDLE
expect_fail() {
  local needle="$1"
  shift
  local -a envs=()
  while [[ "$1" != "--" ]]; do envs+=("$1"); shift; done
  shift
  local out rc
  out="$(env "${envs[@]}" timeout 30 "$@" 2>&1 >/dev/null)"
  rc=$?
  if ((rc == 0 || rc == 124)); then
    fail "'$*' (${envs[*]}) exited $rc: $out"
    return
  fi
  local lines
  lines="$(grep -c . <<<"$out")"
  if ! grep -qF -- "$needle" <<<"$out"; then
    fail "'$*' (${envs[*]}) does not name '$needle': $out"
  elif [[ "$lines" != 1 ]]; then
    fail "'$*' (${envs[*]}) printed $lines lines, not one: $out"
  else
    ok
    echo "  ok: $(basename "$1"): $out"
  fi
}

b="$work/bad"
mkdir -p "$b"
cp "$s"/*.pem "$s"/governance.p7s "$b/"
for id in plant wbc mpc perception; do cp -r "$s/$id" "$b/$id"; done
rm "$b/plant/key.pem"                                   # missing private key
cp -r "$s/wbc" "$b/wrongkey" && cp "$s/mpc/key.pem" "$b/wrongkey/key.pem"   # another identity's key
cp -r "$s/wbc" "$b/otherca" && cp "$work/other/plant/cert.pem" "$work/other/plant/key.pem" "$b/otherca/"
cp -r "$s/wbc" "$b/swapped" && cp "$s/mpc/permissions.p7s" "$b/swapped/permissions.p7s"
cp -r "$s/wbc" "$b/garbage" && echo "not a certificate" >"$b/garbage/cert.pem"
cp -r "$s/wbc" "$b/forged" && cp "$work/other/perception/permissions.p7s" "$b/forged/permissions.p7s"
sed 's/ENCRYPT/NONE/' "$s/governance.p7s" >"$b/tampered_governance.p7s"
topic="$bin/stride-topic"
for vendor in fast cyclone; do
  run=(-- "$topic" list --dds "$vendor" --domain "$domain" --wait 0.1)
  expect_fail "no identity is named" "STRIDE_SECURITY_DIR=$b" "STRIDE_SECURITY_IDENTITY=" "STRIDE_SERVICE=" "${run[@]}"
  expect_fail "cannot read the identity certificate '$b/nobody/cert.pem'" "STRIDE_SECURITY_DIR=$b" STRIDE_SECURITY_IDENTITY=nobody "${run[@]}"
  expect_fail "cannot read the private key '$b/plant/key.pem' of identity 'plant' (No such file or directory)" "STRIDE_SECURITY_DIR=$b" STRIDE_SECURITY_IDENTITY=plant "${run[@]}"
  expect_fail "the private key '$b/wrongkey/key.pem' of identity 'wrongkey' does not belong to the identity certificate '$b/wrongkey/cert.pem'" "STRIDE_SECURITY_DIR=$b" STRIDE_SECURITY_IDENTITY=wrongkey "${run[@]}"
  expect_fail "the identity certificate '$b/otherca/cert.pem' of identity 'otherca' is not valid under the identity CA '$b/identity_ca.pem'" "STRIDE_SECURITY_DIR=$b" STRIDE_SECURITY_IDENTITY=otherca "${run[@]}"
  expect_fail "the permissions '$b/swapped/permissions.p7s' of identity 'swapped' grant 'CN=mpc,O=stride', not the subject of the identity certificate" "STRIDE_SECURITY_DIR=$b" STRIDE_SECURITY_IDENTITY=swapped "${run[@]}"
  expect_fail "the identity certificate '$b/garbage/cert.pem' of identity 'garbage' is not a PEM X.509 certificate" "STRIDE_SECURITY_DIR=$b" STRIDE_SECURITY_IDENTITY=garbage "${run[@]}"
  expect_fail "the permissions '$b/forged/permissions.p7s' of identity 'forged' is not signed by the permissions CA" "STRIDE_SECURITY_DIR=$b" STRIDE_SECURITY_IDENTITY=forged "${run[@]}"
done
# a tampered governance (a copy whose signature no longer matches), named as such
cp -r "$b" "$work/bad2" && cp "$b/tampered_governance.p7s" "$work/bad2/governance.p7s"
expect_fail "the governance '$work/bad2/governance.p7s' of identity 'wbc' is not signed by the permissions CA" "STRIDE_SECURITY_DIR=$work/bad2" STRIDE_SECURITY_IDENTITY=wbc -- "$topic" list --dds fast --domain "$domain" --wait 0.1

# the real services: the identity is the service's name ($STRIDE_SERVICE, as deploy/launch.sh sets)
expect_fail "cannot read the private key '$b/plant/key.pem' of identity 'plant'" "STRIDE_SECURITY_DIR=$b" STRIDE_SERVICE=plant -- "$bin/stride-plant" --dds cyclone --domain "$domain" --duration 0.1 --quiet
rm "$b/wbc/permissions.p7s"
expect_fail "cannot read the permissions '$b/wbc/permissions.p7s' of identity 'wbc'" "STRIDE_SECURITY_DIR=$b" STRIDE_SERVICE=wbc -- "$bin/stride-wbc" --dds fast --domain "$domain" --duration 0.1
cp "$work/other/plant/cert.pem" "$b/mpc/cert.pem"
expect_fail "the identity certificate '$b/mpc/cert.pem' of identity 'mpc' is not valid under the identity CA" "STRIDE_SECURITY_DIR=$b" STRIDE_SERVICE=mpc -- "$bin/stride-mpc" --dds fast --domain "$domain" --duration 0.1

# the launcher refuses a service with no identity folder before anything starts
out="$("$src/deploy/launch.sh" --services plant,wbc --bin "$bin" --security-dir "$work/other" --domain "$domain" --dry-run 2>&1)"
rc=$?
[[ $rc == 2 ]] && grep -q "service 'wbc' has no identity in '$work/other'" <<<"$out" && ok ||
  fail "launch.sh --security-dir without the wbc identity: rc $rc: $out"
# a mixed placement whose identities would let Fast DDS start the handshake is refused with the fix
# (the default subjects: plant's GUID is below wbc's); identities issued for it pass
out="$("$src/deploy/launch.sh" --services plant,wbc --dds plant=fast,wbc=cyclone --bin "$bin" --security-dir "$s" --domain "$domain" --dry-run 2>&1)"
rc=$?
[[ $rc == 2 ]] && grep -q "plant (fast) would start the DDS Security handshake with wbc (cyclone).*--vendors" <<<"$out" && ok ||
  fail "launch.sh did not refuse a Fast-starts placement: rc $rc: $out"
"$setup" --out "$work/placed" --bin "$bin" --quiet --identities plant,wbc --vendors plant=fast,wbc=cyclone
out="$("$src/deploy/launch.sh" --services plant,wbc --dds plant=fast,wbc=cyclone --bin "$bin" --security-dir "$work/placed" --domain "$domain" --dry-run 2>&1)"
[[ $? == 0 ]] && ok || fail "launch.sh refused identities issued with --vendors: $out"
p_plant="$("$bin/stride-security-policy" guid-prefix "$work/placed/plant/cert.pem" | cut -c1-2)"
p_wbc="$("$bin/stride-security-policy" guid-prefix "$work/placed/wbc/cert.pem" | cut -c1-2)"
((16#$p_plant >= 16#c0 && 16#$p_wbc < 16#c0)) && ok "--vendors: GUID prefixes plant (fast) 0x$p_plant, wbc (cyclone) 0x$p_wbc" ||
  fail "--vendors: plant 0x$p_plant, wbc 0x$p_wbc"
out="$("$src/deploy/launch.sh" --services plant --bin "$bin" --peers 198.18.0.10,198.18.0.11 --address 198.18.0.10 --secure --dry-run 2>&1)"
rc=$?
[[ $rc == 2 ]] && grep -q "secure with --peers needs the identities of one CA" <<<"$out" && ok || fail "launch.sh --peers --secure without --security-dir: rc $rc: $out"
out="$("$src/deploy/launch.sh" --services plant --bin "$bin" --peers 198.18.0.10,198.18.0.11 --address 198.18.0.10 --dry-run 2>&1)"
[[ $? == 0 && "$out" == *"warning: --peers on an open DDS domain"* && "$out" != *STRIDE_SECURITY_DIR* ]] && ok ||
  fail "launch.sh --peers open: $out"
out="$(STRIDE_SECURITY_DIR="$s" "$src/deploy/launch.sh" --services plant --bin "$bin" --peers 198.18.0.10,198.18.0.11 --address 198.18.0.10 --insecure --dry-run 2>&1)"
[[ $? == 0 && "$out" != *STRIDE_SECURITY_DIR* && "$out" != *warning* ]] && ok || fail "launch.sh --peers --insecure: $out"
out="$("$src/deploy/launch.sh" --services plant,wbc --bin "$bin" --secure --logs "$work/logs" --dry-run 2>&1)"
[[ $? == 0 && "$out" == *"STRIDE_SECURITY_DIR=$work/logs/security"*"STRIDE_SECURITY_IDENTITY=wbc"* ]] && ok ||
  fail "launch.sh --secure --dry-run: $out"

echo "$checks passed, $failures failed"
((failures == 0))
