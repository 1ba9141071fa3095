#!/usr/bin/env bash
# DDS Security end to end, with a keystore from scripts/keystore.sh (docs/reliability.md):
#   the commander's command is accepted and seen in the state;
#   the observer reads the state, and its command is refused before it leaves (no writer);
#   the outsider (another CA) and an unsecured participant read nothing and command nothing,
#   and the sim logs the refused participant; the state is unchanged by all three;
#   the SROS2 environment works like --security;
#   a missing file, a bad signature, an expired certificate, a key of another identity, and a
#   missing enclave each exit 2 at start, naming the file and the reason;
#   the GUI --connect with the commander's enclave renders the secured sim.
# Usage: e2e_security.sh SIM CMD ECHO GUI KEYSTORE_SH
SIM=$1 CMD=$2 ECHO=$3 GUI=$4 KEYSTORE=$5
DOMAIN_OFFSET=131
source "$(dirname "$0")/e2e_lib.sh"
KS=$WORK/ks
E=$KS/enclaves
bash "$KEYSTORE" "$KS" >/dev/null || fail "keystore.sh failed"

# Fast DDS prints its own security errors in colour; we look at our lines only.
ours() { grep -v $'\e\[' "$1" | grep -v 'Function' || true; }

"$SIM" --realtime --dds --allow-remote-commands --law vnhc-attract --security "$E/sim" --domain "$DOMAIN" \
  --vehicle-id "$VEHICLE" --duration 600 >"$WORK/sim.out" 2>&1 &
SIM_PID=$!; PIDS+=("$SIM_PID")
common=(--domain "$DOMAIN" --vehicle-id "$VEHICLE")

# The commander: accepted, and the state shows it.
"$CMD" --security "$E/commander" "${common[@]}" --timeout 20 gains --k-z 2.5 >"$WORK/c.out" 2>&1 \
  || { cat "$WORK/c.out" "$WORK/sim.out"; fail "the commander's command: exit $?"; }
grep -q accepted "$WORK/c.out" || { cat "$WORK/c.out"; fail "the commander's command was not accepted"; }

# The observer: reads; its command never leaves it (exit 4, the reason names its permissions).
"$CMD" --security "$E/observer" "${common[@]}" --timeout 3 gains --k-z 7 >"$WORK/o.out" 2>&1; rc=$?
[ "$rc" -eq 4 ] || { cat "$WORK/o.out"; fail "the observer's command exited $rc, not 4 (refused)"; }
grep -q "may not publish sightline/command" "$WORK/o.out" || { ours "$WORK/o.out"; fail "no reason for the observer"; }

# The outsider and an unsecured participant: nothing read, nothing answered.
"$CMD" --security "$E/outsider" "${common[@]}" --timeout 3 gains --k-z 9 >"$WORK/x.out" 2>&1; rc=$?
[ "$rc" -eq 5 ] || { ours "$WORK/x.out"; fail "the outsider's command exited $rc, not 5 (no ack)"; }
"$ECHO" --security "$E/outsider" "${common[@]}" --count 1 --timeout 3 >"$WORK/xe.out" 2>&1; rc=$?
[ "$rc" -eq 5 ] || { ours "$WORK/xe.out"; fail "the outsider's echo exited $rc, not 5 (timeout)"; }
"$CMD" "${common[@]}" --timeout 3 gains --k-z 9 >"$WORK/u.out" 2>&1; rc=$?
[ "$rc" -eq 5 ] || { cat "$WORK/u.out"; fail "the unsecured command exited $rc, not 5 (no ack)"; }
"$ECHO" "${common[@]}" --count 1 --timeout 3 >"$WORK/ue.out" 2>&1; rc=$?
[ "$rc" -eq 5 ] || { cat "$WORK/ue.out"; fail "the unsecured echo exited $rc, not 5: it read a secured sim"; }
grep -q "refused participant" "$WORK/sim.out" || { ours "$WORK/sim.out"; fail "the sim did not log the refused outsider"; }

# The state: the commander's gain, nobody else's; read by the observer, through the environment.
ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce ROS_SECURITY_KEYSTORE=$KS ROS_SECURITY_ENCLAVE=/observer \
  "$ECHO" "${common[@]}" --count 1 --timeout 20 >"$WORK/oe.out" 2>&1 \
  || { ours "$WORK/oe.out"; fail "the observer's echo (SROS2 environment): exit $?"; }
grep -q "k_z 2.5 " "$WORK/oe.out" || { ours "$WORK/oe.out"; fail "the state does not carry the commander's k_z 2.5 alone"; }

# The GUI, secured as the commander, draws the sim (its screenshot line names the sim time it
# shows); unsecured it receives nothing.
"$GUI" --headless --connect --security "$E/commander" "${common[@]}" --frames 3000 --size 160x120 \
  --screenshot "$WORK/secured.png" >"$WORK/g.out" 2>&1 || { ours "$WORK/g.out"; fail "the secured GUI: exit $?"; }
grep -q "wrote screenshot .*, sim time [0-9]" "$WORK/g.out" || { ours "$WORK/g.out"; fail "the secured GUI drew no sample"; }
"$GUI" --headless --connect "${common[@]}" --frames 300 --size 160x120 --screenshot "$WORK/plain.png" \
  >"$WORK/gp.out" 2>&1 || { cat "$WORK/gp.out"; fail "the unsecured GUI: exit $?"; }
grep -q "no sample received yet" "$WORK/gp.out" || { cat "$WORK/gp.out"; fail "the unsecured GUI drew the secured sim"; }

kill -INT "$SIM_PID"; wait_pid "$SIM_PID" 20
PIDS=()
[ "$WAIT_RC" -eq 0 ] || { ours "$WORK/sim.out"; fail "sim exited with $WAIT_RC after SIGINT"; }

# Bad enclaves: exit 2 at start, naming the file and the reason.
bad() {  # bad NAME EXPECTED_TEXT: the sim refuses enclave $WORK/bad/NAME
  "$SIM" --dds --security "$WORK/bad/$1" --domain "$DOMAIN" --duration 0.1 >"$WORK/bad.out" 2>&1; local rc=$?
  [ "$rc" -eq 2 ] || { cat "$WORK/bad.out"; fail "enclave '$1': exit $rc, not 2"; }
  grep -qF -- "$2" "$WORK/bad.out" || { cat "$WORK/bad.out"; fail "enclave '$1': no '$2' in the message"; }
}
mkdir -p "$WORK/bad"
for c in missing signature mismatch expired; do cp -r "$E/commander" "$WORK/bad/$c"; done
rm "$WORK/bad/missing/key.pem"
bad missing "bad/missing/key.pem: missing"
sed -i 's|sightline/command<|sightline/commandX<|' "$WORK/bad/signature/permissions.p7s"
bad signature "bad/signature/permissions.p7s: bad signature"
cp "$E/observer/key.pem" "$WORK/bad/mismatch/key.pem"
bad mismatch "bad/mismatch/key.pem: does not match cert.pem"
# An expired certificate for the commander's key, signed by the right CA (openssl ca sets dates).
X=$WORK/expired-ca; mkdir -p "$X"; : >"$X/index.txt"; echo 01 >"$X/serial"
cat >"$X/ca.cnf" <<EOF
[ ca ]
default_ca = c
[ c ]
database = $X/index.txt
new_certs_dir = $X
serial = $X/serial
default_md = sha256
policy = p
[ p ]
commonName = supplied
organizationName = optional
EOF
openssl req -new -key "$E/commander/key.pem" -subj "/O=Sightline/CN=commander" -out "$X/req.csr" 2>/dev/null
openssl ca -batch -config "$X/ca.cnf" -cert "$KS/public/ca.cert.pem" -keyfile "$KS/private/ca.key.pem" \
  -in "$X/req.csr" -out "$WORK/bad/expired/cert.pem" -startdate 20200101000000Z -enddate 20200102000000Z \
  -notext >/dev/null 2>&1 || fail "openssl ca could not make the expired certificate"
bad expired "bad/expired/cert.pem: expired on Jan  2 00:00:00 2020"
ROS_SECURITY_ENABLE=true ROS_SECURITY_KEYSTORE=$KS ROS_SECURITY_ENCLAVE=/nobody \
  "$SIM" --dds --domain "$DOMAIN" --duration 0.1 >"$WORK/env.out" 2>&1; rc=$?
[ "$rc" -eq 2 ] && grep -q "ROS_SECURITY_ENCLAVE.*is not a directory" "$WORK/env.out" \
  || { cat "$WORK/env.out"; fail "a missing enclave in the environment: exit $rc"; }
check_shm
echo PASS
