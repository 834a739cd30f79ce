#!/usr/bin/env bash
# Soak: both services at 1 kHz for a long time over an impaired link, then the books.
# Not part of ctest/CI (10 minutes by default); run it by hand:
#
#   tests/soak/soak.sh [-b BUILD_DIR] [-d SECONDS] [-l LOSS] [-t DELAY_S] [-w WARMUP_S]
#                      [-s STATION_VENDOR] [-v VEHICLE_VENDOR] [-D DOMAIN] [-o OUT_DIR] [-k]
#
# Defaults: build dir ./build, 600 s, 5 % Bernoulli loss and 20 ms delay on both directions
# (link.impair.reference on the station, link.impair.feedback on the vehicle), warm-up 60 s
# (or a fifth of the run if shorter), fastdds station, cyclonedds vehicle, domain 39, output
# in a fresh temp dir, recordings deleted at the end unless -k.
#
# Pass criteria (exit 0 only if all hold; each is printed with its figure):
#   1. no crash: both services exit 0;
#   2. zero unexplained rejects: every validation verdict except "accepted" is 0 on both
#      sides (with a fixed delay and no reordering there is nothing legitimate to reject);
#   3. RSS growth < 1 MB after warm-up: VmRSS of each process sampled every 5 s
#      (/proc/<pid>/status), max after warm-up minus the sample at the end of warm-up;
#   4. every sent sequence accounted for, per direction: sequences in <stream>/sent (the
#      sender's log) missing from <stream>/received (the receiver's log), counted between
#      the first and the last sequence received, must match what the sender's link layer
#      dropped (dropped_loss + dropped_outage on its "link <stream>" line) plus what never
#      reached the link layer (the 1 kHz thread's single-slot mailbox overwritten before the
#      publisher thread took it: logged sent - offered). The link counters are run totals,
#      so the window's share is estimated: |missing - expected| <= 3 sigma (binomial) + 2
#      + SOAK_DDS_LOSS_MAX (default 0, samples DDS itself may lose on loopback). Also: the
#      link layer's own books balance (offered = delivered + dropped - duplicated + in
#      flight at exit) and no sequence is received that was never sent.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$(cd "$here/../.." && pwd)"
build="$src/build"
duration=600
loss=0.05
delay=0.02
warmup=""
station_vendor=fastdds
vehicle_vendor=cyclonedds
domain=39
out=""
keep=0
while getopts "b:d:l:t:w:s:v:D:o:kh" opt; do
  case "$opt" in
    b) build="$OPTARG" ;;
    d) duration="$OPTARG" ;;
    l) loss="$OPTARG" ;;
    t) delay="$OPTARG" ;;
    w) warmup="$OPTARG" ;;
    s) station_vendor="$OPTARG" ;;
    v) vehicle_vendor="$OPTARG" ;;
    D) domain="$OPTARG" ;;
    o) out="$OPTARG" ;;
    k) keep=1 ;;
    h) sed -n '2,27p' "$0"; exit 0 ;;
    *) echo "soak.sh: bad option (see -h)" >&2; exit 2 ;;
  esac
done
if [[ -z "$warmup" ]]; then
  warmup=$(python3 -c "print(min(60.0, $duration / 5.0))")
fi
station_bin="$build/services/station/teleop-station"
vehicle_bin="$build/services/vehicle/teleop-vehicle"
log_bin="$build/services/log/teleop-log"
for b in "$station_bin" "$vehicle_bin" "$log_bin"; do
  [[ -x "$b" ]] || { echo "soak.sh: $b not built (ninja -C $build teleop-station teleop-vehicle teleop-log)" >&2; exit 2; }
done
[[ -n "$out" ]] || out="$(mktemp -d /tmp/teleop-soak.XXXXXX)"
mkdir -p "$out"
echo "soak: ${duration} s, loss ${loss}, delay ${delay} s each way, warm-up ${warmup} s, station ${station_vendor}," \
     "vehicle ${vehicle_vendor}, domain ${domain}, output in ${out}"

impair() {  # stream seed
  cat <<EOF
link:
  impair:
    $1:
      enabled: true
      delay_s: $delay
      loss: {kind: bernoulli, p: $loss}
      seed: $2
EOF
}
{ cat "$src/deploy/config/station.yaml"; echo; impair reference 7; } > "$out/station.yaml"
{ cat "$src/deploy/config/vehicle.yaml"; echo; impair feedback 8; } > "$out/vehicle.yaml"
scenario="$src/deploy/scenarios/push_and_slide.yaml"

vehicle_duration=$(python3 -c "print($duration + 2)")
"$vehicle_bin" --config "$out/vehicle.yaml" --vendor "$vehicle_vendor" --domain "$domain" \
  --duration "$vehicle_duration" --log "$out/vehicle.mcap" > "$out/vehicle.out" 2>&1 &
vpid=$!
"$station_bin" --config "$out/station.yaml" --vendor "$station_vendor" --domain "$domain" --scenario "$scenario" \
  --duration "$duration" --log "$out/station.mcap" > "$out/station.out" 2>&1 &
spid=$!
cleanup() {
  for p in $spid $vpid; do kill -TERM "$p" 2>/dev/null || true; done
}
trap cleanup INT TERM

echo "t_s,station_rss_kb,vehicle_rss_kb" > "$out/rss.csv"
t0=$(date +%s.%N)
rss() { awk '/^VmRSS:/ {print $2}' "/proc/$1/status" 2>/dev/null || echo ""; }
while kill -0 "$spid" 2>/dev/null || kill -0 "$vpid" 2>/dev/null; do
  t=$(python3 -c "print(round($(date +%s.%N) - $t0, 1))")
  echo "$t,$(rss "$spid"),$(rss "$vpid")" >> "$out/rss.csv"
  sleep 5
done
set +e
wait "$spid"; station_rc=$?
wait "$vpid"; vehicle_rc=$?
set -e
trap - INT TERM

# The books need the sequence numbers of both directions, exported by the project's own tool.
for pair in "station:teleop/v1/reference/sent" "vehicle:teleop/v1/reference/received" \
            "vehicle:teleop/v1/feedback/sent" "station:teleop/v1/feedback/received"; do
  who="${pair%%:*}"; channel="${pair#*:}"
  name="$(echo "$channel" | tr '/' '_')"
  "$log_bin" export "$out/$who.mcap" --channel "$channel" --csv --out "$out/$name.csv" || true
done

set +e
python3 - "$out" "$station_rc" "$vehicle_rc" "$warmup" <<'EOF'
import csv, os, re, sys

out, station_rc, vehicle_rc, warmup = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
dds_loss_max = int(os.environ.get("SOAK_DDS_LOSS_MAX", "0"))
ok = True

def check(name, passed, figure):
    global ok
    ok = ok and passed
    print(f"soak: [{'PASS' if passed else 'FAIL'}] {name}: {figure}")

def counts(text, prefix):
    for line in text.splitlines():
        if line.startswith(prefix):
            return {k: float(v) for k, v in re.findall(r"([A-Za-z_][A-Za-z0-9_.]*)=(-?[0-9.]+)", line)}
    return {}

sout = open(os.path.join(out, "station.out")).read()
vout = open(os.path.join(out, "vehicle.out")).read()
check("no crash", station_rc == 0 and vehicle_rc == 0, f"station exit {station_rc}, vehicle exit {vehicle_rc}")

rejects = {}
for who, text, prefix in [("vehicle reference", vout, "vehicle: reference "), ("station feedback", sout, "station: feedback "),
                          ("station state", sout, "station: state ")]:
    c = counts(text, prefix)
    rejects[who] = {k: v for k, v in c.items() if k != "accepted" and v != 0} if c else {"summary line": "missing"}
check("zero unexplained rejects", all(not r for r in rejects.values()),
      "; ".join(f"{w}: {r or 'none'}" for w, r in rejects.items()))

rows = list(csv.DictReader(open(os.path.join(out, "rss.csv"))))
worst = []
for col in ("station_rss_kb", "vehicle_rss_kb"):
    series = [(float(r["t_s"]), int(r[col])) for r in rows if r[col]]
    after = [kb for t, kb in series if t >= warmup]
    if len(after) < 2:
        worst.append((col, None, None, None))
        continue
    worst.append((col, after[0], max(after), max(after) - after[0]))
check("RSS growth < 1 MB after warm-up",
      all(w[3] is not None and w[3] < 1024 for w in worst),
      ", ".join(f"{c[:-7]} {a} -> max {m} kB (+{g} kB)" if g is not None else f"{c[:-7]}: too few samples"
                for c, a, m, g in worst))

def sequences(name):
    path = os.path.join(out, name + ".csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return [int(r["header.sequence_number"]) for r in csv.DictReader(f)]

for stream, sender, sender_out, receiver_name in [("reference", "station", sout, "teleop_v1_reference_received"),
                                                  ("feedback", "vehicle", vout, "teleop_v1_feedback_received")]:
    sent = sequences(f"teleop_v1_{stream}_sent")
    received = sequences(receiver_name)
    link = counts(sender_out, f"{sender}: link {stream} ")
    if sent is None or received is None or not link:
        check(f"{stream}: every sent sequence accounted for", False, "a log or the link line is missing")
        continue
    sent_set, recv_set = set(sent), set(received)
    # Before the receiver is discovered and after it stops, samples go nowhere: count only the
    # window from the first to the last sequence received. The link layer's counters are
    # totals over the whole run; per sample, a drop is a seeded Bernoulli draw, so the
    # drops inside the window are the total scaled by the window's share of what was
    # offered, give or take binomial noise: the check is missing == expected within 3 sigma.
    lo, hi = min(recv_set), max(recv_set)
    window = [s for s in sent if lo <= s <= hi]
    missing = len([s for s in window if s not in recv_set])
    foreign = len(recv_set - sent_set)
    dropped = link.get("dropped_loss", 0) + link.get("dropped_outage", 0)
    offered = link.get("offered", 0)
    mailbox = max(len(sent) - offered, 0)  # logged by the 1 kHz thread, never given to the link layer
    share = len(window) / max(len(sent), 1)
    expected = (dropped + mailbox) * share
    sigma = (expected * (1.0 - share)) ** 0.5  # hypergeometric: drops falling inside the window
    residue = missing - expected
    in_link = offered - link.get("delivered", 0) - dropped + link.get("duplicated", 0)
    check(f"{stream}: every sent sequence accounted for",
          abs(residue) <= 3.0 * sigma + 2.0 + dds_loss_max and foreign == 0 and 0 <= in_link <= 1000,
          f"sent {len(sent)}, in the receiver's window {len(window)}, received {len(recv_set)} distinct, "
          f"missing {missing} vs expected {expected:.1f} (link dropped {dropped:.0f} = "
          f"{100.0 * dropped / max(offered, 1):.2f} % of {offered:.0f} offered, mailbox overwrites {mailbox:.0f}, "
          f"window share {share:.4f}): residue {residue:+.1f} (3 sigma {3.0 * sigma:.1f}); link in flight at exit "
          f"{in_link:.0f}; received-but-never-sent {foreign}; link mean delay {link.get('mean_delay_ms', 0):.2f} ms")

loop_s = counts(sout, "station: loop ")
loop_v = counts(vout, "vehicle: loop ")
print("soak: station loop:", next((l for l in sout.splitlines() if l.startswith("station: loop")), "?"))
print("soak: vehicle loop:", next((l for l in vout.splitlines() if l.startswith("vehicle: loop")), "?"))
print("soak: station rtt:", next((l for l in sout.splitlines() if l.startswith("station: rtt_us")), "?"))
print("soak: vehicle:", next((l for l in vout.splitlines() if l.startswith("vehicle: mode=")), "?"))
print("soak:", "PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
EOF
rc=$?
set -e
if [[ "$keep" == 0 ]]; then
  rm -f "$out"/*.mcap "$out"/*.csv.tmp
  find "$out" -name 'teleop_v1_*.csv' -delete
fi
echo "soak: details in $out"
exit $rc
