#!/usr/bin/env bash
# scripts/keystore.sh DIR: a DDS Security keystore for Sightline in the SROS2 layout, made with
# openssl alone (docs/reliability.md, "Security"). DIR must not exist yet or be empty.
#
#   DIR/public/ca.cert.pem            the CA (identity and permissions, as `ros2 security` makes it)
#   DIR/private/ca.key.pem
#   DIR/enclaves/governance.xml|.p7s  discovery, liveliness and every topic encrypted;
#                                     read and write access control on every topic
#   DIR/enclaves/<name>/              identity_ca.cert.pem cert.pem key.pem permissions_ca.cert.pem
#                                     governance.p7s permissions.xml permissions.p7s
# Enclaves:
#   sim        publishes sightline/state, sightline/command_ack and the --ros2 topics (rt/*);
#              subscribes to sightline/command
#   commander  publishes sightline/command; subscribes to sightline/state, sightline/command_ack
#              (the GUI --connect, sightline-cmd, sightline-echo)
#   observer   subscribes to sightline/state, sightline/command_ack and rt/* only
#   outsider   the commander's rights, but its certificate is signed by another CA (DIR/other/)
# Every certificate is valid for 10 years from now; the keys are ECDSA P-256 (what PKI-DH takes).
set -euo pipefail
DIR=${1:?usage: keystore.sh DIR}
if [ -e "$DIR" ] && [ -n "$(ls -A "$DIR" 2>/dev/null)" ]; then
  echo "keystore.sh: $DIR exists and is not empty" >&2
  exit 2
fi
command -v openssl >/dev/null || { echo "keystore.sh: needs openssl (apt-get install -y openssl)" >&2; exit 2; }
mkdir -p "$DIR"/{public,private,enclaves,other}
DAYS=3650

# ca NAME DIR: a self-signed ECDSA CA in DIR/NAME.cert.pem, DIR/NAME.key.pem.
ca() {
  openssl ecparam -name prime256v1 -genkey -noout -out "$2/$1.key.pem"
  openssl req -x509 -new -key "$2/$1.key.pem" -sha256 -days "$DAYS" -subj "/O=Sightline/CN=$1" \
    -addext "basicConstraints=critical,CA:TRUE" -out "$2/$1.cert.pem" 2>/dev/null
}
ca ca "$DIR/private"
mv "$DIR/private/ca.cert.pem" "$DIR/public/ca.cert.pem"
ca other_ca "$DIR/other"
CA_CERT=$DIR/public/ca.cert.pem CA_KEY=$DIR/private/ca.key.pem

# sign IN OUT CERT KEY: S/MIME-sign a governance or permissions document (what the builtin
# Access-Permissions plugin verifies against permissions_ca).
sign() { openssl smime -sign -text -in "$1" -out "$2" -signer "$3" -inkey "$4" 2>/dev/null; }

# Read and write access control and encryption everywhere; no unauthenticated participant.
cat >"$DIR/enclaves/governance.xml" <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign "$DIR/enclaves/governance.xml" "$DIR/enclaves/governance.p7s" "$CA_CERT" "$CA_KEY"
sign "$DIR/enclaves/governance.xml" "$DIR/other/governance.p7s" "$DIR/other/other_ca.cert.pem" "$DIR/other/other_ca.key.pem"

# topics TAG "NAME ...": <TAG><topics><topic>NAME</topic>...</topics></TAG> (names split on
# spaces, never globbed: rt/* is a DDS topic expression, not a path)
topics() {
  local tag=$1 names
  read -ra names <<<"$2"
  printf '          <%s><topics>' "$tag"
  for t in "${names[@]}"; do printf '<topic>%s</topic>' "$t"; done
  # Every partition: a sim's publisher is in the default one and in sightline.vehicle.<id>
  # (dds/participant.hpp), and a client follows one vehicle through its partition.
  printf '</topics><partitions><partition>*</partition></partitions></%s>\n' "$tag"
}

# enclave NAME SIGNER_CERT SIGNER_KEY GOVERNANCE PUBLISH SUBSCRIBE (space-separated topic lists)
enclave() {
  local name=$1 ca_cert=$2 ca_key=$3 gov=$4 pub=$5 sub=$6 d=$DIR/enclaves/$1
  mkdir -p "$d"
  openssl ecparam -name prime256v1 -genkey -noout -out "$d/key.pem"
  openssl req -new -key "$d/key.pem" -subj "/O=Sightline/CN=$name" -out "$d/req.csr" 2>/dev/null
  openssl x509 -req -in "$d/req.csr" -CA "$ca_cert" -CAkey "$ca_key" -CAcreateserial -sha256 -days "$DAYS" \
    -out "$d/cert.pem" 2>/dev/null
  rm -f "$d/req.csr"
  cp "$ca_cert" "$d/identity_ca.cert.pem"
  cp "$ca_cert" "$d/permissions_ca.cert.pem"
  cp "$gov" "$d/governance.p7s"
  local subject not_before not_after
  subject=$(openssl x509 -in "$d/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
  not_after=$(date -u -d "+$DAYS days" +%Y-%m-%dT%H:%M:%S)
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
EOF
    if [ -n "$pub" ]; then topics publish "$pub"; fi
    if [ -n "$sub" ]; then topics subscribe "$sub"; fi
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$d/permissions.xml"
  sign "$d/permissions.xml" "$d/permissions.p7s" "$ca_cert" "$ca_key"
}

STATE=sightline/state CMD=sightline/command ACK=sightline/command_ack
GOV=$DIR/enclaves/governance.p7s
enclave sim "$CA_CERT" "$CA_KEY" "$GOV" "$STATE $ACK rt/*" "$CMD"
enclave commander "$CA_CERT" "$CA_KEY" "$GOV" "$CMD" "$STATE $ACK"
enclave observer "$CA_CERT" "$CA_KEY" "$GOV" "" "$STATE $ACK rt/*"
enclave outsider "$DIR/other/other_ca.cert.pem" "$DIR/other/other_ca.key.pem" "$DIR/other/governance.p7s" \
  "$CMD" "$STATE $ACK"
rm -f "$DIR"/private/*.srl "$DIR"/other/*.srl "$DIR"/public/*.srl
chmod 600 "$DIR"/private/*.key.pem "$DIR"/other/*.key.pem "$DIR"/enclaves/*/key.pem
echo "keystore.sh: wrote $DIR (enclaves: sim commander observer outsider)"
