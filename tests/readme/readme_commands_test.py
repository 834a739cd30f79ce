#!/usr/bin/env python3
"""Every shell command README.md shows runs as written.

The commands are extracted from the README's ```sh blocks (a trailing `# comment` dropped)
and must match CHECKS below one for one, so neither can drift: a new README command without
a check, or a check whose command left the README, fails. Each check runs its command as
written, from a scratch folder where `deploy/` is the source tree's, with the build's
executables on PATH, adding only what a seconds-long run needs (a --duration, the peer the
command talks to, a recording the next command reads); the added arguments are listed in
each check. Two commands are inherently long (deploy/demo.sh: 4.5 min, deploy/test.sh: the
whole suite): only their --help runs.

Everything runs in a private network namespace with its own /dev/shm (unshare), so the
deployed configs' domain 0 meets nothing else; the two-machine pair runs in two more
namespaces joined by a veth with the overlays' addresses (10.77.0.1, 10.77.0.2). Needs root
(ip netns, as the netns suite); exit 77 (skipped) when no namespace can be made.

usage: readme_commands_test.py SOURCE_DIR BUILD_DIR
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import yaml

SRC, BUILD = (os.path.abspath(a) for a in sys.argv[1:3])
BINS = ["services/station", "services/vehicle", "services/log", "services/linkcheck", "services/identify"]
# Upper bound of any one command here: seconds of run plus start-up on a loaded 2-core machine.
TIMEOUT_S = 120


def readme_commands():
    text = open(os.path.join(SRC, "README.md")).read()
    cmds = []
    for block in re.findall(r"```sh\n(.*?)```", text, re.S):
        for line in block.splitlines():
            line = re.sub(r"\s+#.*$", "", line).strip()
            if line:
                cmds.append(" ".join(line.split()))
    return cmds


def run(args, expect=0, **kw):
    r = subprocess.run(args, capture_output=True, text=True, timeout=TIMEOUT_S, **kw)
    out = r.stdout + r.stderr
    if r.returncode != expect:
        raise AssertionError(f"{' '.join(args)}: exit {r.returncode}, expected {expect}\n{out}")
    return out


def expect_in(needle, out, what):
    if needle not in out:
        raise AssertionError(f"{what}: '{needle}' not in the output\n{out}")


def summary(path):
    with open(path) as f:
        return yaml.safe_load(f)


# --- the checks, one per README command ------------------------------------------------------

def demo(cmd):  # long: --help only
    expect_in("demo.sh", run(cmd.split() + ["--help"]), cmd)


def test_sh(cmd):  # the whole suite: --help only
    expect_in("test.sh", run(cmd.split() + ["--help"]), cmd)


def two_machines(vehicle_cmd, station_cmd):
    # Two network namespaces joined by a veth with the overlays' addresses (the two machines),
    # as deploy/netns/two_hosts.sh makes them; + --duration, --log and --summary.
    ns = {"vehicle": f"readme-veh-{os.getpid()}", "station": f"readme-sta-{os.getpid()}"}
    try:
        for n in ns.values():
            run(["ip", "netns", "add", n])
        run(["ip", "link", "add", "vh0", "netns", ns["vehicle"], "type", "veth", "peer", "name", "st0",
             "netns", ns["station"]])
        for side, dev, addr in (("vehicle", "vh0", "10.77.0.1"), ("station", "st0", "10.77.0.2")):
            for cmd in (["link", "set", "lo", "up"], ["addr", "add", addr + "/24", "dev", dev], ["link", "set", dev, "up"]):
                run(["ip", "-n", ns[side]] + cmd)
        # DDS binds only the overlay's interface: wait until both ends are up (carrier; a veth
        # comes up within milliseconds, 5 s is for a loaded machine).
        deadline = time.monotonic() + 5
        while not all("LOWER_UP" in run(["ip", "-n", ns[side], "link", "show", dev])
                      for side, dev in (("vehicle", "vh0"), ("station", "st0"))):
            if time.monotonic() > deadline:
                raise AssertionError("the veth between the two namespaces did not come up within 5 s")
            time.sleep(0.05)
        exec_in = lambda side: ["ip", "netns", "exec", ns[side]]
        vehicle = subprocess.Popen(exec_in("vehicle") + vehicle_cmd.split() +
                                   ["--duration", "14", "--log", "vehicle.mcap", "--summary", "vehicle_summary.yaml"],
                                   stdout=open("vehicle.out", "w"), stderr=subprocess.STDOUT)
        out = run(exec_in("station") + station_cmd.split() +
                  ["--duration", "6", "--log", "station.mcap", "--summary", "station_summary.yaml"])
        vehicle.send_signal(signal.SIGINT)
        if vehicle.wait(timeout=TIMEOUT_S) != 0:
            raise AssertionError(f"{vehicle_cmd}: exit {vehicle.returncode}\n{open('vehicle.out').read()}")
    finally:
        for n in ns.values():
            subprocess.run(["ip", "netns", "del", n], capture_output=True)
    s = summary("station_summary.yaml")
    if s["rtt_us"]["n"] == 0:  # an echo came back: both directions over the two addresses
        raise AssertionError(f"{station_cmd}: no round trip over the two-machine configs\n{out}")


def log_info(cmd):  # run.mcap: the vehicle's recording of the two-machine run
    shutil.copy("vehicle.mcap", "run.mcap")
    expect_in("vehicle/pose_W", run(cmd.split()), cmd)


def log_export(cmd):  # as written without the optional parts, then with them (F = pose.csv)
    base = cmd.split("[")[0].split()
    out = run(base)
    expect_in("p[0],p[1],p[2]", out.splitlines()[0] if out else "", cmd)
    run(base + ["--every", "10", "--out", "pose.csv"])
    rows = open("pose.csv").read().splitlines()
    full = len(out.splitlines()) - 1
    if not rows or not (full // 10 <= len(rows) - 1 <= full // 10 + 1):
        raise AssertionError(f"{cmd}: --every 10 wrote {len(rows) - 1} rows of {full}")


def log_recover(cmd):  # torn.mcap: run.mcap cut at 60 %, as a killed recorder leaves it
    data = open("run.mcap", "rb").read()
    open("torn.mcap", "wb").write(data[: len(data) * 6 // 10])
    run(cmd.split())
    expect_in("vehicle/pose_W", run(["teleop-log", "info", "fixed.mcap"]), "info of the recovered file")


def linkcheck(cmd):  # + its peer (the vehicle's config answers) and --warmup 0.5 --duration 1
    pong = subprocess.Popen(["teleop-linkcheck", "--config", "deploy/config/vehicle.yaml"],
                            stdout=open("pong.out", "w"), stderr=subprocess.STDOUT)
    try:
        expect_in("lost=", run(cmd.split() + ["--warmup", "0.5", "--duration", "1", "--summary", "ping.yaml"]), cmd)
        s = summary("ping.yaml")
        if s["role"] != "ping" or s["rtt_us"]["n"] == 0:
            raise AssertionError(f"{cmd}: {s}")
    finally:
        pong.send_signal(signal.SIGINT)
    if pong.wait(timeout=TIMEOUT_S) != 0:
        raise AssertionError(f"the pong side: exit {pong.returncode}\n{open('pong.out').read()}")


def identify(cmd):  # on a synthetic 10 s pair (readme_identify_logs): a real one takes a 34 s run
    run([os.path.join(BUILD, "tests/readme/readme_identify_logs"), "."])
    run(cmd.split())
    s = summary("identified.yaml")
    if not s:
        raise AssertionError(f"{cmd}: empty identified.yaml")


VEHICLE_2M = ("teleop-vehicle --config deploy/config/vehicle.yaml "
              "--config deploy/config/vehicle_two_machines.yaml")
STATION_2M = ("teleop-station --config deploy/config/station.yaml "
              "--config deploy/config/station_two_machines.yaml")
# In order: later checks read what earlier ones wrote.
CHECKS = [
    ("deploy/demo.sh", demo),
    ("deploy/test.sh", test_sh),
    (VEHICLE_2M, None),  # run together with the next one
    (STATION_2M, lambda c: two_machines(VEHICLE_2M, c)),
    ("teleop-log info run.mcap", log_info),
    ("teleop-log export run.mcap --channel vehicle/pose_W --csv [--every 10] [--out F]", log_export),
    ("teleop-log recover torn.mcap --out fixed.mcap", log_recover),
    ("teleop-linkcheck --config deploy/config/station.yaml", linkcheck),
    ("teleop-identify station.mcap vehicle.mcap --out identified.yaml", identify),
]


def main():
    readme = readme_commands()
    listed = [c for c, _ in CHECKS]
    missing = [c for c in readme if c not in listed]
    stale = [c for c in listed if c not in readme]
    if missing or stale:
        print("README commands without a check:", missing, "\nchecks whose command is not in the README:", stale)
        return 1
    work = tempfile.mkdtemp(prefix="readme_commands_")
    os.symlink(os.path.join(SRC, "deploy"), os.path.join(work, "deploy"))
    os.chdir(work)
    os.environ["PATH"] = os.pathsep.join([os.path.join(BUILD, b) for b in BINS] + [os.environ["PATH"]])
    failed = 0
    for cmd, check in CHECKS:
        if check is None:
            continue
        try:
            check(cmd)
            print("ok  ", cmd)
        except (AssertionError, subprocess.TimeoutExpired, OSError) as e:
            failed += 1
            print("FAIL", cmd, "\n    ", str(e).replace("\n", "\n     "))
    print(f"{len(readme)} README commands, {failed} failed (scratch folder {work})")
    return 1 if failed else 0


def in_namespace():
    """Re-runs this script in a private network + mount namespace; returns its exit code."""
    script = ("ip link set lo up && mount -t tmpfs tmpfs /dev/shm && "
              'TELEOP_README_NS=1 exec "$0" "$@"')
    for unshare in (["unshare", "--net", "--mount"],):
        probe = subprocess.run(unshare + ["true"], capture_output=True)
        if probe.returncode == 0:
            return subprocess.run(unshare + ["--propagation", "private", "bash", "-c", script, sys.executable,
                                             os.path.abspath(__file__)] + sys.argv[1:]).returncode
    print("readme_commands_test: cannot make a network namespace (unshare); skipped")
    return 77


if __name__ == "__main__":
    sys.exit(main() if os.environ.get("TELEOP_README_NS") else in_namespace())
