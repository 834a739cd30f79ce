#!/usr/bin/env bash
# Creates everything DDS Security needs for station/vehicle pairs: an identity CA and a
# permissions CA, one identity (certificate + private key) per service, and the S/MIME-signed
# governance and permissions documents. Only Debian's openssl is used.
#
#   deploy/security/make_security.sh OUT_DIR [--vehicles "1 2"] [--ca-name NAME]
#                                    [--domains MIN-MAX] [--days N] [--force]
#
# OUT_DIR gets (and a .gitignore with "*": generated keys are never committed):
#   identity_ca.pem  permissions_ca.pem      trust anchors every participant is given
#   ca/*.key                                 the CA keys (keep offline in a real deployment)
#   governance.xml   governance.p7s          one per domain set, signed by the permissions CA
#   <name>/cert.pem <name>/key.pem           for station-<id>, vehicle-<id>, observer
#   <name>/permissions.xml <name>/permissions.p7s
#   <name>/dds_security.yaml                 the `dds.security:` section for that identity
#   <name>/guid_prefix                       the first 6 bytes of the GUID prefix DDS Security
#                                            derives from the certificate's subject
#   mixed_vendors.txt                        per vehicle id, which identity must be on Cyclone
#                                            DDS for a mixed Fast DDS/Cyclone pair to work
#
# Rules (DESIGN.md §3, topics teleop/v<id>/...):
#   station-<id>: publishes teleop/v<id>/reference; subscribes teleop/v<id>/feedback and
#                 teleop/v<id>/vehicle_state. Also teleop-linkcheck's ping (publish) / pong.
#   vehicle-<id>: publishes teleop/v<id>/feedback and teleop/v<id>/vehicle_state; subscribes
#                 teleop/v<id>/reference. Also teleop-linkcheck's pong (publish) / ping.
#   observer:     a valid identity that may only subscribe to teleop/v*/vehicle_state (a
#                 ground monitor); it can never command anything.
# Everything not granted is denied (<default>DENY</default>), and the governance makes every
# teleop topic read- and write-access-controlled, so a participant without a grant cannot
# even create the entity. Unauthenticated participants are refused, discovery, liveliness and
# the whole RTPS message are protected, and the payloads are encrypted (AES-GCM-GMAC).
#
# Mixed vendors (docs/security.md): the participant with the lower GUID initiates the PKI-DH
# handshake, and the handshake only completes when the initiator is Cyclone DDS 0.10 (Fast DDS
# 2.9 initiates with DH, which Cyclone rejects). DDS Security fixes the first 47 bits of the
# GUID prefix to SHA-256 of the DER subject, so which identity initiates is a property of the
# certificates, not of the vendors: mixed_vendors.txt says it for each station/vehicle pair.
#
# --ca-name makes a distinct CA (e.g. a second run with --ca-name rogue into another folder
# gives identities a secure participant must refuse). Keys are EC P-256: both Fast DDS 2.9
# and Cyclone 0.10 accept ECDSA-SHA256 identities, and they are quick to generate.
set -euo pipefail
export LC_ALL=C  # byte order for the GUID prefix comparison below

usage() {
  sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
}

out=""
vehicles="1"
ca_name="teleop"
domains="0-230"
days=3650
force=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --vehicles) vehicles="${2:?--vehicles needs a list of ids}"; shift 2 ;;
    --ca-name) ca_name="${2:?--ca-name needs a name}"; shift 2 ;;
    --domains) domains="${2:?--domains needs MIN-MAX}"; shift 2 ;;
    --days) days="${2:?--days needs a number}"; shift 2 ;;
    --force) force=1; shift ;;
    -h|--help) usage ;;
    -*) echo "make_security.sh: unknown option '$1'" >&2; usage ;;
    *) [[ -z "$out" ]] || { echo "make_security.sh: more than one OUT_DIR ('$out', '$1')" >&2; exit 2; }
       out="$1"; shift ;;
  esac
done
[[ -n "$out" ]] || { echo "make_security.sh: OUT_DIR is required" >&2; usage; }
for id in $vehicles; do
  [[ "$id" =~ ^[0-9]+$ ]] || { echo "make_security.sh: --vehicles: '$id' is not a vehicle id (a number)" >&2; exit 2; }
done
[[ "$ca_name" =~ ^[A-Za-z0-9_.-]+$ ]] || { echo "make_security.sh: --ca-name '$ca_name': use letters, digits, _ . -" >&2; exit 2; }
[[ "$domains" =~ ^([0-9]+)-([0-9]+)$ ]] || { echo "make_security.sh: --domains '$domains' must be MIN-MAX" >&2; exit 2; }
dmin="${BASH_REMATCH[1]}"; dmax="${BASH_REMATCH[2]}"
(( dmin <= dmax && dmax <= 230 )) || { echo "make_security.sh: --domains '$domains': need MIN <= MAX <= 230 (Cyclone refuses larger ids in these documents)" >&2; exit 2; }
[[ "$days" =~ ^[1-9][0-9]*$ ]] || { echo "make_security.sh: --days '$days' must be a positive number" >&2; exit 2; }
command -v openssl >/dev/null || { echo "make_security.sh: openssl not found (apt-get install openssl)" >&2; exit 1; }

if [[ -e "$out/identity_ca.pem" && $force -eq 0 ]]; then
  echo "make_security.sh: '$out' already holds a CA; pass --force to replace it" >&2
  exit 1
fi
mkdir -p "$out/ca"
out="$(cd "$out" && pwd)"
printf '*\n' > "$out/.gitignore"
umask 077  # private keys readable by their owner only

# Validity of the grants; the certificates get --days too.
not_before="$(date -u +%Y-%m-%dT%H:%M:%S -d '-1 day')"
not_after="$(date -u +%Y-%m-%dT%H:%M:%S -d "+$days days")"

ec_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$1" 2>/dev/null; }

make_ca() {  # name file-stem
  local subj="/O=${ca_name}/CN=${ca_name} $1"
  ec_key "$out/ca/$2.key"
  openssl req -new -x509 -sha256 -days "$days" -key "$out/ca/$2.key" -subj "$subj" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$out/$2.pem"
}

sign_smime() {  # in.xml out.p7s
  # Clear-signed (detached) S/MIME with a text/plain part, what both vendors' builtin
  # Access-Permissions plugins verify against the permissions CA.
  openssl smime -sign -text -in "$1" -out "$2" -signer "$out/permissions_ca.pem" \
    -inkey "$out/ca/permissions_ca.key"
}

make_identity() {  # name
  local dir="$out/$1"
  mkdir -p "$dir"
  ec_key "$dir/key.pem"
  # A single CN: both vendors compare the permissions' subject_name with the certificate's
  # subject, and one RDN leaves no room for RDN-order or spacing differences.
  openssl req -new -sha256 -key "$dir/key.pem" -subj "/CN=$1" -out "$dir/cert.csr"
  printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' > "$dir/ext.cnf"
  openssl x509 -req -sha256 -days "$days" -in "$dir/cert.csr" -CA "$out/identity_ca.pem" \
    -CAkey "$out/ca/identity_ca.key" -CAcreateserial -CAserial "$out/ca/identity_ca.srl" \
    -extfile "$dir/ext.cnf" -out "$dir/cert.pem" 2>/dev/null
  rm -f "$dir/cert.csr" "$dir/ext.cnf"
}

# The first 6 bytes of the GUID prefix of the identity in $1/cert.pem, as both vendors derive
# it (DDS Security 1.1, 9.3.3): 0x80 | the first 47 bits of SHA-256(DER subject), as "f1.fe...".
guid_prefix() {
  local cert="$1/cert.pem" der line off hl len hash i b prev out=""
  der="$(mktemp)"
  openssl x509 -in "$cert" -outform DER -out "$der"
  # The subject is the 6th field of tbsCertificate (version, serial, signature, issuer,
  # validity, subject): the 6th depth-2 element.
  line="$(openssl asn1parse -inform DER -in "$der" | grep -E '^ *[0-9]+:d=2 ' | sed -n 6p)"
  [[ "$line" =~ ^\ *([0-9]+):d=2\ +hl=\ *([0-9]+)\ +l=\ *([0-9]+)\ +cons:\ SEQUENCE ]] ||
    { echo "make_security.sh: cannot find the subject of $cert" >&2; rm -f "$der"; exit 1; }
  off="${BASH_REMATCH[1]}"; hl="${BASH_REMATCH[2]}"; len="${BASH_REMATCH[3]}"
  hash="$(tail -c +"$((off + 1))" "$der" | head -c "$((hl + len))" | openssl dgst -sha256 -r | cut -c1-12)"
  rm -f "$der"
  prev=1  # the flag bit shifted in front of the hash
  for i in 0 1 2 3 4 5; do
    b=$((16#${hash:$((2 * i)):2}))
    out+="$(printf '%02x' $(( ((prev & 1) << 7) | (b >> 1) )))"
    [[ $i -lt 5 ]] && out+="."
    prev=$b
  done
  echo "$out"
}

xml_head='<?xml version="1.0" encoding="UTF-8"?>'
domains_xml="<domains><id_range><min>${dmin}</min><max>${dmax}</max></id_range></domains>"

write_grant() {  # name "pub topics" "sub topics"
  local name="$1" pub="$2" sub="$3" dir="$out/$1" t
  {
    echo "$xml_head"
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
    echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
    echo '  <permissions>'
    echo "    <grant name=\"${name}\">"
    echo "      <subject_name>CN=${name}</subject_name>"
    echo "      <validity><not_before>${not_before}</not_before><not_after>${not_after}</not_after></validity>"
    echo '      <allow_rule>'
    echo "        ${domains_xml}"
    if [[ -n "$pub" ]]; then
      echo '        <publish><topics>'
      for t in $pub; do echo "          <topic>${t}</topic>"; done
      echo '        </topics></publish>'
    fi
    if [[ -n "$sub" ]]; then
      echo '        <subscribe><topics>'
      for t in $sub; do echo "          <topic>${t}</topic>"; done
      echo '        </topics></subscribe>'
    fi
    echo '      </allow_rule>'
    echo '      <default>DENY</default>'
    echo '    </grant>'
    echo '  </permissions>'
    echo '</dds>'
  } > "$dir/permissions.xml"
  sign_smime "$dir/permissions.xml" "$dir/permissions.p7s"
  cat > "$dir/dds_security.yaml" <<EOF
# dds.security section for identity '${name}' (generated by make_security.sh)
security:
  enabled: true
  identity_ca: ${out}/identity_ca.pem
  identity_certificate: ${dir}/cert.pem
  private_key: ${dir}/key.pem
  permissions_ca: ${out}/permissions_ca.pem
  governance: ${out}/governance.p7s
  permissions: ${dir}/permissions.p7s
EOF
}

make_ca "identity CA" identity_ca
make_ca "permissions CA" permissions_ca

# One rule for every teleop topic, then a catch-all: anything else on these domains is
# access-controlled too, so it is denied unless a grant names it.
{
  echo "$xml_head"
  echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
  echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">'
  echo '  <domain_access_rules>'
  echo '    <domain_rule>'
  echo "      ${domains_xml}"
  echo '      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>'
  echo '      <enable_join_access_control>true</enable_join_access_control>'
  echo '      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>'
  echo '      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>'
  echo '      <rtps_protection_kind>SIGN</rtps_protection_kind>'
  echo '      <topic_access_rules>'
  for expr in 'teleop/v*/*' '*'; do
    echo '        <topic_rule>'
    echo "          <topic_expression>${expr}</topic_expression>"
    echo '          <enable_discovery_protection>true</enable_discovery_protection>'
    echo '          <enable_liveliness_protection>true</enable_liveliness_protection>'
    echo '          <enable_read_access_control>true</enable_read_access_control>'
    echo '          <enable_write_access_control>true</enable_write_access_control>'
    echo '          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>'
    echo '          <data_protection_kind>ENCRYPT</data_protection_kind>'
    echo '        </topic_rule>'
  done
  echo '      </topic_access_rules>'
  echo '    </domain_rule>'
  echo '  </domain_access_rules>'
  echo '</dds>'
} > "$out/governance.xml"
sign_smime "$out/governance.xml" "$out/governance.p7s"

for id in $vehicles; do
  make_identity "station-$id"
  # ping/pong: teleop-linkcheck between the two machines (station pings, vehicle answers).
  write_grant "station-$id" "teleop/v$id/reference teleop/v$id/ping" \
    "teleop/v$id/feedback teleop/v$id/vehicle_state teleop/v$id/pong"
  make_identity "vehicle-$id"
  write_grant "vehicle-$id" "teleop/v$id/feedback teleop/v$id/vehicle_state teleop/v$id/pong" \
    "teleop/v$id/reference teleop/v$id/ping"
done
make_identity observer
write_grant observer "" "teleop/v*/vehicle_state"

for d in "$out"/*/; do
  [[ -f "$d/cert.pem" ]] && guid_prefix "$d" > "$d/guid_prefix"
done
{
  echo "# Mixed Fast DDS 2.9 / Cyclone DDS 0.10 secure pairs (generated by make_security.sh):"
  echo "# the identity with the lower GUID prefix initiates the handshake and must be on Cyclone."
  for id in $vehicles; do
    s="$(cat "$out/station-$id/guid_prefix")"; v="$(cat "$out/vehicle-$id/guid_prefix")"
    if [[ "$s" < "$v" ]]; then first="station-$id"; else first="vehicle-$id"; fi
    echo "vehicle $id: station-$id $s, vehicle-$id $v: cyclonedds must hold $first"
  done
} > "$out/mixed_vendors.txt"

# Self-check: every certificate chains to the identity CA, every document verifies against
# the permissions CA. A broken openssl setup fails here, not at DDS discovery time.
for d in "$out"/*/; do
  [[ -f "$d/cert.pem" ]] || continue
  openssl verify -CAfile "$out/identity_ca.pem" "$d/cert.pem" >/dev/null
  openssl smime -verify -in "$d/permissions.p7s" -CAfile "$out/permissions_ca.pem" -out /dev/null 2>/dev/null
done
openssl smime -verify -in "$out/governance.p7s" -CAfile "$out/permissions_ca.pem" -out /dev/null 2>/dev/null

echo "make_security.sh: CA '${ca_name}', vehicles [${vehicles}], domains ${dmin}-${dmax} -> ${out}"
grep -v '^#' "$out/mixed_vendors.txt" | sed 's/^/make_security.sh: mixed vendors: /'
