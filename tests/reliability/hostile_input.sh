#!/usr/bin/env bash
# Hostile input on the wire (issue #16 §2): stride-plant runs alone in realtime while stride-rogue
# floods stride/joint_command from a raw Cyclone writer with over-limit, infinite and NaN torques,
# PD gains and targets demanding far over the limits, sequence numbers going backwards and absurd
# sim times (tests/reliability/rogue.cpp).
#
#   hostile_input.sh BIN_DIR DOMAIN PLANT_VENDOR
#
# Passes when the plant runs its whole duration and exits 0, rejected (and logged) the non-finite
# commands at the bus, and, in its CSV log, every applied joint torque is finite and within the
# joint's effort limit from the URDF, at every tick.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$1" domain="$2" vendor="$3"
work="$(mktemp -d "${TMPDIR:-/tmp}/stride-hostile.XXXXXX")"
trap 'rm -rf "$work"' EXIT
kRunSeconds=4

scenario="$work/stand_hostile.yaml"
sed -e 's/^name: stand_flat/name: stand_hostile/' -e 's/stop_on_fall: true/stop_on_fall: false/' \
  "$root/deploy/scenarios/stand_flat.yaml" >"$scenario"

echo "== hostile JointCommands into a plant on $vendor, domain $domain"
"$bin/stride-plant" --dds "$vendor" --domain "$domain" --scenario "$scenario" --mode realtime \
  --duration "$kRunSeconds" --log-dir "$work/run" >"$work/plant.log" 2>&1 &
plant=$!
sleep 0.5
"$bin/stride-rogue" --domain "$domain" --duration "$((kRunSeconds - 1))" >"$work/rogue.log" 2>&1
rogue_status=$?
wait "$plant"
plant_status=$?
sed 's/^/rogue| /' "$work/rogue.log"

failures=0
check() {
  if [[ "$2" == 0 ]]; then echo "ok   - $1"; else echo "FAIL - $1"; failures=$((failures + 1)); fi
}
check "the rogue ran (exit $rogue_status)" "$rogue_status"
check "the plant ran its whole ${kRunSeconds} s and exited 0 (exit $plant_status)" "$plant_status"
grep -q "rejected a message with a non-finite value in field 'torque" "$work/plant.log"
check "the plant's bus rejected the non-finite JointCommands (logged once)" $?
python3 - "$work/run/stand_hostile.csv" "$root/common/model/robots/mit_humanoid.urdf" <<'PY'
import csv, math, sys, xml.etree.ElementTree as ET
effort = {j.get("name"): float(j.find("limit").get("effort"))
          for j in ET.parse(sys.argv[2]).getroot().iter("joint") if j.find("limit") is not None}
rows = list(csv.DictReader(open(sys.argv[1])))
worst, bad = {}, []
for r in rows:
    for k, v in r.items():
        if not k.startswith("tau_"):
            continue
        name = k[4:]
        x = float(v)
        if not math.isfinite(x) or abs(x) > effort[name] * (1 + 1e-9):
            bad.append((r["time"], k, v))
        worst[name] = max(worst.get(name, 0.0), abs(x))
ratio = max(worst[n] / effort[n] for n in worst)
print(f"ticks {len(rows)}, joints {len(worst)}, largest |tau|/effort {ratio:.6f}")
if bad:
    print("torques non-finite or over the limit:", bad[:5])
sys.exit(1 if bad or len(rows) < 1000 or ratio < 0.99 else 0)
PY
check "every applied torque finite and within its effort limit, and the limits were reached" $?
if ((failures > 0)); then sed 's/^/plant| /' "$work/plant.log" | tail -n 30; fi
exit $((failures > 0))
