#!/usr/bin/env bash
# sightline-cmd against a running sim: exit codes 0 / 4 / 5 / 2, the effect of accepted gains in
# the published state, refusals keep the previous values, and --allow-remote-commands.
# Usage: e2e_cmd.sh SIM CMD ECHO
SIM=$1 CMD=$2 ECHO=$3
source "$(dirname "$0")/e2e_lib.sh"
OTHER_DOMAIN=$(( (DOMAIN + 1) % 220 + 10 ))
UNUSED_DOMAIN=$(( (DOMAIN + 2) % 220 + 10 ))

"$SIM" --realtime --dds --allow-remote-commands --domain "$DOMAIN" --vehicle-id "$VEHICLE" --duration 600 \
  >"$WORK/sim.out" 2>&1 &
SIM_PID=$!; PIDS+=("$SIM_PID")
# (half speed: the unstable zero dynamics take the orbit out of the regular set after ~20 s of
# sim time, longer than this script takes)
"$SIM" --realtime --speed 0.5 --dds --domain "$OTHER_DOMAIN" --vehicle-id "$VEHICLE" --duration 600 >"$WORK/sim2.out" 2>&1 &
SIM2_PID=$!; PIDS+=("$SIM2_PID")

# expect CODE PATTERN -- ARGS...: runs sightline-cmd, checks its exit code and output.
expect() {
  local code=$1 pattern=$2; shift 3
  local out rc
  out=$("$CMD" "$@" 2>&1); rc=$?
  echo "sightline-cmd $* -> $rc: $out"
  [ "$rc" -eq "$code" ] || fail "sightline-cmd $*: exit $rc, expected $code"
  echo "$out" | grep -q -- "$pattern" || fail "sightline-cmd $*: output lacks '$pattern'"
}
last_state() {  # the sim's current state: a fresh echo starts with it (paused: an "update" line)
  "$ECHO" --domain "$DOMAIN" --vehicle "$VEHICLE" --count 1 --timeout 20 | tail -1
}

D=(--domain "$DOMAIN" --vehicle "$VEHICLE" --timeout 10)
expect 0 "accepted: set-gains" -- "${D[@]}" gains --k-z 2 --k-yaw 3 --k-pitch 4
expect 0 "accepted: set-gains" -- "${D[@]}" gains --k-z 1   # k_yaw, k_pitch from the state
# (accepted = applied: every state published after the ack carries the new gains)
state=$(last_state); echo "state: $state"
echo "$state" | grep -q "gains=(k_z 1 k_yaw 3 k_pitch 4) regular" || fail "published state does not show gains (1,3,4)"

expect 4 "finite"             -- "${D[@]}" gains --k-z nan --k-yaw 1 --k-pitch 1
expect 4 "must be >= 0"       -- "${D[@]}" gains --k-z -1 --k-yaw 1 --k-pitch 1
expect 4 "too stiff"          -- "${D[@]}" gains --k-z 1e6 --k-yaw 1 --k-pitch 1
expect 4 "unknown vehicle"    -- --domain "$DOMAIN" --vehicle "nobody-$$" --timeout 10 speed 1
expect 4 "unknown scenario 'no-such-scenario'" -- "${D[@]}" reset no-such-scenario
expect 4 "speed must be"      -- "${D[@]}" speed 0
state=$(last_state); echo "state: $state"
echo "$state" | grep -q "gains=(k_z 1 k_yaw 3 k_pitch 4) regular" || fail "a refused command changed the sim"

expect 4 "--allow-remote-commands" -- --domain "$OTHER_DOMAIN" --vehicle "$VEHICLE" --timeout 10 pause
expect 5 "no acknowledgement" -- --domain "$UNUSED_DOMAIN" --vehicle "$VEHICLE" --timeout 2 pause
expect 5 "no state"           -- --domain "$UNUSED_DOMAIN" --vehicle "$VEHICLE" --timeout 2 gains --k-z 1
expect 2 "at least one"       -- "${D[@]}" gains
expect 2 "subcommand is required" -- "${D[@]}" frobnicate
expect 2 "unknown law 'pid'"  -- "${D[@]}" law pid

expect 0 "accepted: pause"    -- "${D[@]}" pause
state=$(last_state); echo "state: $state"
echo "$state" | grep -q "paused" || fail "the published state does not say paused"
# While paused (sim time stands still, so the orbit cannot depart meanwhile): task, law, speed,
# kick are accepted and their effect shows in the published state.
expect 0 "accepted: set-task" -- "${D[@]}" task --altitude 0.6
expect 0 "accepted: set-law"  -- "${D[@]}" law vnhc-generic
expect 0 "accepted: speed"    -- "${D[@]}" speed 2
state=$(last_state); echo "state: $state"
echo "$state" | grep -q "law=vnhc-generic z0=0.6 speed=2" || fail "task, law or speed not in the published state"
expect 0 "accepted: kick"     -- "${D[@]}" kick --dv 0,0,0.05
# The flight laws' gains and the wind travel too; omitted parts come from the state.
expect 0 "accepted: set-law"  -- "${D[@]}" law vnhc-level
expect 0 "accepted: set-gains" -- "${D[@]}" gains --k-roll 3 --lambda-roll 2
expect 0 "accepted: wind"     -- "${D[@]}" disturbance --wind 0.1,0,0
expect 0 "accepted: wind"     -- "${D[@]}" disturbance --gust 0,0.2,0 --gust-period 0.5
expect 4 "disturbance.gust_period" -- "${D[@]}" disturbance --gust-period -1
state=$(last_state); echo "state: $state"
echo "$state" | grep -q "gains=(k_z 1 k_yaw 3 k_pitch 4 k_roll 3 lambda_roll 2) regular law=vnhc-level" \
  || fail "the level law's gains are not in the published state"
echo "$state" | grep -q "wind=\[0.1, 0, 0\] N + \[0, 0.2, 0\] N sin(2 pi t / 0.5 s)" || fail "the wind is not in the published state"
expect 2 "give --wind"        -- "${D[@]}" disturbance
expect 0 "accepted: speed"    -- "${D[@]}" speed 1
# A real vehicle (still paused): the airframe, its rotors, what the law sees and believes.
expect 0 "accepted: set-vehicle" -- "${D[@]}" vehicle crazyflie
expect 4 "actuators.time_constant" -- "${D[@]}" actuators --time-constant -0.01
expect 4 "hover thrust"       -- "${D[@]}" actuators --speed-max 1700
expect 0 "accepted: set-actuators" -- "${D[@]}" actuators --time-constant 0.03
expect 4 "estimate.delay"     -- "${D[@]}" estimate --delay 0.0005
expect 4 "estimate.position_noise" -- "${D[@]}" estimate --position-noise nan
expect 0 "accepted: set-estimate" -- "${D[@]}" estimate --position-noise 0.001 --delay 0.002
expect 4 "law_model.mass"     -- "${D[@]}" law-model --mass -1
expect 0 "accepted: set-law-model" -- "${D[@]}" law-model --mass 0.033
expect 4 "vehicle.preset"     -- "${D[@]}" vehicle hummingbird
expect 2 "unknown model 'jet'" -- "${D[@]}" actuators --model jet
state=$(last_state); echo "state: $state"
echo "$state" | grep -q "vehicle=crazyflie rotors=(" || fail "the Crazyflie's rotors are not in the published state"
echo "$state" | grep -q "noise 0.001,0,0,0 bias \[0,0,0\] delay 0.002 s) law_mass=0.033" \
  || fail "the estimate or the law's model is not in the published state"
expect 0 "accepted: set-vehicle" -- "${D[@]}" vehicle paper
expect 0 "accepted: step"     -- "${D[@]}" step 10
expect 0 "accepted: resume"   -- "${D[@]}" resume
expect 0 "accepted: reset"    -- "${D[@]}" reset vertical-kick
# sightline-echo --csv - writes the CSV contract to stdout (running again: a paused sim writes
# no rows, and the echo would wait out its timeout for them).
header=$("$ECHO" --domain "$DOMAIN" --vehicle "$VEHICLE" --count 3 --timeout 20 --csv - | head -1)
[ "$header" = "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,f,tau1,tau2,tau3,e_pt,e_z,mu_z,mu_yaw,mu_pitch,rho,s3,wind_est_x,wind_est_y,wind_est_z,rotor1,rotor2,rotor3,rotor4,saturated" ] \
  || fail "echo --csv - header: $header"

# Clean shutdown on SIGINT / SIGTERM: exit status 0, nothing left in /dev/shm.
kill -INT "$SIM_PID"; wait_pid "$SIM_PID" 20
[ "$WAIT_RC" -eq 0 ] || { cat "$WORK/sim.out"; fail "sim exited with $WAIT_RC after SIGINT"; }
kill -TERM "$SIM2_PID"; wait_pid "$SIM2_PID" 20
[ "$WAIT_RC" -eq 0 ] || { cat "$WORK/sim2.out"; fail "sim exited with $WAIT_RC after SIGTERM"; }
PIDS=()
check_shm
echo "PASS"
