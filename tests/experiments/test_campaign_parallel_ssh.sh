#!/usr/bin/env bash
# stride-campaign spread over two workers by GNU parallel over ssh: two sshd on loopback ports
# (keys and configuration made here, nothing of the system's ssh set-up is used or changed) stand
# for two machines; "stride-campaign jobs grid" writes one command per run, GNU parallel runs them
# on both workers (one at a time each), and "stride-campaign collect grid" builds the table. The
# campaign folder is shared (here: the same disk; on real machines an NFS folder, see
# docs/experiments.md). Asserts both workers ran jobs and the table holds every run once.
#   test_campaign_parallel_ssh.sh BIN_DIR WORK_DIR PORT_BASE
set -euo pipefail
bin="$1"
work="$2"
port0="$3"
for tool in parallel /usr/sbin/sshd ssh ssh-keygen; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: $tool is not installed (deploy/install-deps.sh installs parallel, openssh-server)"
    exit 0
  fi
done
rm -rf "$work"
mkdir -p "$work/ssh"
fail() { echo "FAIL: $*" >&2; exit 1; }

# two sshd on 127.0.0.1, stopped by pid on exit
ssh-keygen -q -t ed25519 -N "" -f "$work/ssh/host_key"
ssh-keygen -q -t ed25519 -N "" -f "$work/ssh/user_key"
cp "$work/ssh/user_key.pub" "$work/ssh/authorized_keys"
mkdir -p /run/sshd
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
{
  echo "StrictHostKeyChecking no"
  echo "UserKnownHostsFile /dev/null"
  echo "LogLevel ERROR"
  echo "BatchMode yes"
} >"$work/ssh/config"
for w in 1 2; do
  port=$((port0 + w - 1))
  cat >"$work/ssh/sshd_$w.conf" <<CONF
ListenAddress 127.0.0.1
Port $port
HostKey $work/ssh/host_key
AuthorizedKeysFile $work/ssh/authorized_keys
PermitRootLogin prohibit-password
PasswordAuthentication no
KbdInteractiveAuthentication no
UsePAM no
StrictModes no
PidFile $work/ssh/sshd_$w.pid
CONF
  /usr/sbin/sshd -D -e -f "$work/ssh/sshd_$w.conf" 2>"$work/ssh/sshd_$w.log" &
  pids+=($!)
  cat >>"$work/ssh/config" <<CONF
Host worker$w
  HostName 127.0.0.1
  Port $port
  User $(id -un)
  IdentityFile $work/ssh/user_key
CONF
done
ssh_cmd="ssh -F $work/ssh/config"
for w in 1 2; do
  for _ in $(seq 1 100); do
    $ssh_cmd "worker$w" true 2>/dev/null && break
    sleep 0.1
  done
  $ssh_cmd "worker$w" true || { cat "$work/ssh/sshd_$w.log"; fail "cannot reach worker$w"; }
done

# the grid's runs as jobs, spread over the two workers
grid=(--controllers tsc --fx=-50:0:50 --tau=0:20:20 --out "$work/campaign")
"$bin/stride-campaign" jobs grid "${grid[@]}" >"$work/jobs.txt"
[[ $(wc -l <"$work/jobs.txt") -eq 4 ]] || fail "expected 4 jobs, got: $(cat "$work/jobs.txt")"
parallel --will-cite --ssh "$ssh_cmd" -S 1/worker1,1/worker2 --joblog "$work/joblog.txt" \
  <"$work/jobs.txt" >"$work/parallel.out" 2>"$work/parallel.err" ||
  { cat "$work/parallel.err"; fail "parallel"; }
"$bin/stride-campaign" collect grid "${grid[@]}" >"$work/collect.out" 2>&1 ||
  { cat "$work/collect.out"; fail "collect"; }
python3 - "$work" <<'PY' || fail "results"
import csv, sys
d = sys.argv[1]
jobs = list(csv.DictReader(open(d + "/joblog.txt"), delimiter="\t"))
hosts = {j["Host"] for j in jobs}
assert len(jobs) == 4 and all(j["Exitval"] == "0" for j in jobs), jobs
assert hosts == {"worker1", "worker2"}, hosts
rows = list(csv.DictReader(open(d + "/campaign/results.csv")))
got = sorted((float(r["fx"]), float(r["tau"]), r["survived"]) for r in rows)
assert len(got) == 4, got
outcome = {(fx, tau): s for fx, tau, s in got}
assert outcome[(0.0, 0.0)] == "True" and outcome[(-50.0, 20.0)] == "False", outcome
per_host = {h: sum(1 for j in jobs if j["Host"] == h) for h in sorted(hosts)}
print(f"4 runs over GNU parallel/ssh: {per_host}; outcomes {outcome}")
PY
echo "test_campaign_parallel_ssh: ok"
