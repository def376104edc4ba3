#!/bin/bash
# The secure walking stack on every vendor pair: deploy/launch.sh runs stride-plant, stride-wbc
# and stride-mpc with DDS Security (PKI-DH, signed permissions, AES-GCM-GMAC), in lockstep, for the
# vendor mixes below: the single-vendor ones with identities made once (--security-dir), the mixed
# ones with --secure alone (a test CA per run, its identities issued in the handshake order the
# mix needs: deploy/security/setup.sh --vendors). Each run must end as an open one does: the
# plant reaches the end of its sim time walking (every tick answered by a JointCommand from the
# wbc), and the wbc tracks the MPC's plans.
# Then two runs that must fail:
#  - the known mixed-vendor failure of these versions: a Fast DDS plant whose identity starts the
#    handshake with a Cyclone wbc (identities without --vendors; plant's GUID is the lower): the
#    wbc logs Cyclone's "Failed to convert octet sequence to ASN1 integer", the plant times out;
#  - the control: a secure plant and an open wbc (no identity): the plant times out on its first
#    tick (the scenario's 5 s lockstep timeout), so security was on.
# usage: test_security_stack.sh BIN_DIR SOURCE_DIR
set -u
SEC_BIN="$1"
SEC_SRC="$2"
domain=81 # stride/bus/test_domains.hpp: kSecurity, the secure stack
# shellcheck source=tests/security/lib.sh
source "$SEC_SRC/tests/security/lib.sh"
SEC_WORK="$(mktemp -d)"
trap 'sec_stop_launch; sec_cleanup_work' EXIT
sim_seconds="${STRIDE_SECURITY_SIM_SECONDS:-2}"
# walking (the weight shift, then single support from 0.8 s): the wbc tracks the MPC's plans
scenario="$SEC_SRC/deploy/scenarios/walk_main.yaml"

sec_setup "$SEC_WORK/sec" plant,wbc,mpc,monitor || { echo "FAIL: setup.sh"; exit 1; }

summary_field() {
  python3 -c 'import json,sys; print(json.load(open(sys.argv[1])).get(sys.argv[2], ""))' "$1" "$2" 2>/dev/null
}

n=0
for mix in fast cyclone plant=fast,wbc=cyclone,mpc=cyclone plant=cyclone,wbc=fast,mpc=fast; do
  n=$((n + 1))
  logs="$SEC_WORK/run$n"
  security=(--security-dir "$SEC_WORK/sec")
  [[ "$mix" == *=* ]] && security=(--secure)
  t0=$(date +%s.%N)
  t0_clock="$(date +%T.%3N)"
  "$SEC_SRC/deploy/launch.sh" --services plant,wbc,mpc --dds "$mix" --domain "$domain" \
    "${security[@]}" --scenario "$scenario" --bin "$SEC_BIN" --logs "$logs" \
    --arg plant=--duration --arg "plant=$sim_seconds" --duration 90 >"$logs.out" 2>&1
  rc=$?
  t1=$(date +%s.%N)
  wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
  # the launcher's time before the services start (with --secure alone: making the test CA)
  setup_s="$(python3 - "$logs/launch.log" "$t0_clock" <<'EOF'
import sys
def sec(x):
    h, m, s = x.split(":")
    return 3600 * int(h) + 60 * int(m) + float(s)
start = [l.split()[0] for l in open(sys.argv[1]) if " started plant " in l]
print(f"{sec(start[0]) - sec(sys.argv[2]):.1f}" if start else "?")
EOF
)"
  summary="$(sed -n 's/.*summary \([^ ]*\.json\).*/\1/p' "$logs/plant.log" | tail -1)"
  end_reason="" sim_time="" fell="" ticks=""
  if [[ -n "$summary" && -f "$summary" ]]; then
    end_reason="$(summary_field "$summary" end_reason)"
    sim_time="$(summary_field "$summary" sim_time_s)"
    ticks="$(summary_field "$summary" ticks)"
    fell="$(summary_field "$summary" fell)"
  fi
  plans="$(sed -n 's/.*stride-mpc: stopped: .* \([0-9]*\) plans out.*/\1/p' "$logs/mpc.log" | tail -1)"
  echo "  $mix: launch rc $rc, ${wall} s wall (${setup_s} s before the services started); plant: end '$end_reason', sim ${sim_time} s ($ticks ticks answered), fell $fell; mpc plans out ${plans:-?}"
  grep -q "DDS Security on" "$logs/launch.log" && ok || fail "$mix: the launcher did not turn security on"
  if [[ $rc == 0 && "$end_reason" == duration && "$fell" == False ]] &&
    awk -v s="$sim_time" -v d="$sim_seconds" 'BEGIN { exit !(s >= d - 0.002) }'; then
    ok
  else
    fail "$mix: the secure stack did not walk its $sim_seconds s (rc $rc, end '$end_reason', sim '$sim_time', fell '$fell'); plant log: $(tail -3 "$logs/plant.log")"
  fi
  # the wbc took plans: it tracked them once the first single support began
  if grep -q -e "-> tracking" -e "plan expired" "$logs/wbc.log"; then
    ok
  else
    fail "$mix: the wbc never received a plan: $(grep 'mode' "$logs/wbc.log" | tail -3)"
  fi
done

# pair NAME PLANT_VENDOR WBC_VENDOR WBC_SECURITY_DIR: a secure plant and a wbc started by hand (the
# launcher refuses the first case before it starts); the plant's exit status in pair_rc
pair() {
  local name="$1" plant_vendor="$2" wbc_vendor="$3" wbc_dir="$4" logs="$SEC_WORK/$1"
  mkdir -p "$logs"
  STRIDE_SECURITY_DIR="$SEC_WORK/sec" STRIDE_SERVICE=plant timeout 60 "$SEC_BIN/stride-plant" \
    --scenario "$scenario" --dds "$plant_vendor" --domain "$domain" --duration "$sim_seconds" \
    --log-dir "$logs" >"$logs/plant.log" 2>&1 &
  local plant_pid=$!
  if [[ -n "$wbc_dir" ]]; then
    STRIDE_SECURITY_DIR="$wbc_dir" STRIDE_SERVICE=wbc timeout 60 "$SEC_BIN/stride-wbc" \
      --dds "$wbc_vendor" --domain "$domain" --duration 20 >"$logs/wbc.log" 2>&1 &
  else
    env -u STRIDE_SECURITY_DIR timeout 60 "$SEC_BIN/stride-wbc" --dds "$wbc_vendor" \
      --domain "$domain" --duration 20 >"$logs/wbc.log" 2>&1 &
  fi
  local wbc_pid=$!
  wait "$plant_pid"
  pair_rc=$?
  kill -TERM "$wbc_pid" 2>/dev/null
  wait "$wbc_pid" 2>/dev/null
  echo "  $name: plant rc $pair_rc: $(grep -m1 'lockstep' "$logs/plant.log")"
}

pair fast-starts fast cyclone "$SEC_WORK/sec"
asn1="$(grep -m1 -o "Begin handshake reply failed: Failed to convert octet sequence to ASN1 integer" "$SEC_WORK/fast-starts/wbc.log")"
echo "  fast-starts: the Cyclone wbc logged: ${asn1:-nothing of it}"
[[ $pair_rc != 0 && -n "$asn1" ]] && grep -q "timeout: no JointCommand" "$SEC_WORK/fast-starts/plant.log" && ok ||
  fail "a Fast DDS plant starting the handshake with a Cyclone wbc did not fail as documented (rc $pair_rc; wbc: $(head -3 "$SEC_WORK/fast-starts/wbc.log"))"

pair control fast fast ""
[[ $pair_rc != 0 ]] && grep -q "timeout: no JointCommand" "$SEC_WORK/control/plant.log" && ok ||
  fail "a secure plant accepted an open wbc's commands (rc $pair_rc): $(tail -3 "$SEC_WORK/control/plant.log")"
sec_finish
