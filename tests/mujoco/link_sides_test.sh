#!/bin/sh
# Each service links the device libraries of its own side only (readelf -d, DT_NEEDED):
# teleop-station no MuJoCo, teleop-vehicle no libspnav.
#   link_sides_test.sh <teleop-station> <teleop-vehicle>
set -u
station=$1 vehicle=$2 rc=0
needed() { readelf -d "$1" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'; }
if needed "$station" | grep -q '^libmujoco'; then echo "FAIL: $station links MuJoCo"; rc=1; fi
if needed "$vehicle" | grep -q '^libspnav'; then echo "FAIL: $vehicle links libspnav"; rc=1; fi
# And each does link its own (else the check above proves nothing).
if ! needed "$vehicle" | grep -q '^libmujoco'; then echo "FAIL: $vehicle does not link MuJoCo"; rc=1; fi
if ! needed "$station" | grep -q '^libspnav'; then echo "FAIL: $station does not link libspnav"; rc=1; fi
[ $rc -eq 0 ] && echo "station: $(needed "$station" | grep -E 'spnav|mujoco' | tr '\n' ' '); vehicle: $(needed "$vehicle" | grep -E 'spnav|mujoco' | tr '\n' ' ')"
exit $rc
