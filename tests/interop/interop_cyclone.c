/* Cyclone DDS side of the interop test (C, idlc-generated types from idl/sightline.idl).
 *   interop_cyclone DOMAIN VEHICLE_ID N
 * 1. Subscribes to sightline/state and checks N samples of VEHICLE_ID published by a Fast DDS
 *    sim running the default orbit scenario: every value finite, seq strictly increasing, the
 *    quaternion unit, rho = |p - target|, e_z = |z - altitude|, and rho / altitude / s3 on the
 *    line-of-sight orbit (radius 0.9 about the target at z0 = 0.58: rho = sqrt(0.9^2 + 0.58^2)).
 * 2. Publishes a SET_GAINS Command, requires an accepting CommandAck, then sees the gains in the
 *    published state; publishes a NaN gain and requires a refusal whose reason says "finite".
 * Exit 0 on success, 1 on a failed check, 2 on a timeout. Every wait is bounded. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "sightline.h"

#define MAX_SAMPLES 64

#define INTEROP_NAME "interop"
#include "interop_util.h"

static int finite3(const sightline_Vector3* v) { return isfinite(v->x) && isfinite(v->y) && isfinite(v->z); }

static void check_state(const sightline_VehicleState* s) {
  CHECK(finite3(&s->position) && finite3(&s->velocity) && finite3(&s->body_rates) && finite3(&s->torque),
        "non-finite vector at seq %llu", (unsigned long long)s->seq);
  CHECK(isfinite(s->t) && isfinite(s->thrust) && isfinite(s->e_pt) && isfinite(s->e_z) && isfinite(s->mu_z) &&
            isfinite(s->mu_yaw) && isfinite(s->mu_pitch) && isfinite(s->rho) && isfinite(s->s3),
        "non-finite scalar at seq %llu", (unsigned long long)s->seq);
  const sightline_Quaternion* q = &s->attitude;
  CHECK(fabs(q->w * q->w + q->x * q->x + q->y * q->y + q->z * q->z - 1.0) < 1e-9, "quaternion not unit");
  const double dx = s->position.x - s->task.target.x, dy = s->position.y - s->task.target.y,
               dz = s->position.z - s->task.target.z;
  CHECK(fabs(sqrt(dx * dx + dy * dy + dz * dz) - s->rho) < 1e-9, "rho %.17g != |p - target|", s->rho);
  CHECK(fabs(fabs(s->position.z - s->task.altitude) - s->e_z) < 1e-12, "e_z inconsistent");
  /* On the line-of-sight orbit of the default scenario. */
  CHECK(fabs(s->rho - sqrt(0.9 * 0.9 + 0.58 * 0.58)) < 1e-6, "rho %.9f off the orbit", s->rho);
  CHECK(fabs(s->position.z - 0.58) < 1e-6, "altitude %.9f off the orbit", s->position.z);
  CHECK(s->e_pt < 1e-6, "pointing error %.3g", s->e_pt);
  CHECK(s->s3 > 0.5, "s3 = %.3f", s->s3);
  CHECK(s->regularity == 0, "regularity flags %u", s->regularity);
  CHECK(fabs(s->t - 0.001 * (double)s->seq) < 1e-9, "t = %.17g at seq %llu", s->t, (unsigned long long)s->seq);
}

/* Takes what is available; returns the number of valid samples of `vehicle` handled. */
static int take_states(dds_entity_t reader, const char* vehicle, unsigned long long* last_seq, int check,
                       sightline_Gains* last_gains) {
  void* samples[MAX_SAMPLES] = {NULL};
  dds_sample_info_t infos[MAX_SAMPLES];
  const dds_return_t n = dds_take(reader, samples, infos, MAX_SAMPLES, MAX_SAMPLES);
  int handled = 0;
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const sightline_VehicleState* s = samples[i];
    if (strcmp(s->vehicle_id, vehicle) != 0) continue;
    if (check) {
      /* An Update repeats the state (and seq) before it: the bridge sends one to a reader whose
       * match it hears while the stream is quiet, as under load. Steps strictly increase. */
      const int update = s->kind == sightline_SAMPLE_UPDATE;
      if (*last_seq != (unsigned long long)-1)
        CHECK(update ? s->seq >= *last_seq : s->seq > *last_seq, "seq %llu after %llu%s",
              (unsigned long long)s->seq, *last_seq, update ? " (an update)" : "");
      check_state(s);
    }
    *last_seq = s->seq;
    if (last_gains) *last_gains = s->gains;
    ++handled;
  }
  if (n > 0) dds_return_loan(reader, samples, n);
  return handled;
}

/* Sends `cmd` (resending every 250 ms: the sim answers a repeated id again, applies it once)
 * until the target's ack arrives; returns 1 and fills accepted/reason, or 0 on timeout. */
static int send_command(dds_entity_t writer, dds_entity_t ack_reader, sightline_Command* cmd, const char* vehicle,
                        int* accepted, char* reason, size_t reason_size, double timeout_s) {
  const double deadline = now_s() + timeout_s;
  double resend_at = 0;
  while (now_s() < deadline) {
    if (now_s() >= resend_at) {
      dds_write(writer, cmd);
      resend_at = now_s() + 0.25;
    }
    void* samples[MAX_SAMPLES] = {NULL};
    dds_sample_info_t infos[MAX_SAMPLES];
    const dds_return_t n = dds_take(ack_reader, samples, infos, MAX_SAMPLES, MAX_SAMPLES);
    int done = 0;
    for (dds_return_t i = 0; i < n; ++i) {
      const sightline_CommandAck* a = samples[i];
      if (!infos[i].valid_data || a->command_id != cmd->command_id || strcmp(a->vehicle_id, vehicle) != 0) continue;
      *accepted = a->accepted;
      snprintf(reason, reason_size, "%s", a->reason);
      done = 1;
    }
    if (n > 0) dds_return_loan(ack_reader, samples, n);
    if (done) return 1;
    sleep_ms(5);
  }
  return 0;
}

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: interop_cyclone DOMAIN VEHICLE_ID N\n");
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const char* vehicle = argv[2];
  const int wanted = atoi(argv[3]);

  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "interop: dds_create_participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1000);
  const dds_entity_t state_topic = dds_create_topic(participant, &sightline_VehicleState_desc, "sightline/state", NULL, NULL);
  const dds_entity_t cmd_topic = dds_create_topic(participant, &sightline_Command_desc, "sightline/command", NULL, NULL);
  const dds_entity_t ack_topic = dds_create_topic(participant, &sightline_CommandAck_desc, "sightline/command_ack", NULL, NULL);
  const dds_entity_t state_reader = dds_create_reader(participant, state_topic, qos, NULL);  /* VOLATILE */
  const dds_entity_t ack_reader = dds_create_reader(participant, ack_topic, qos, NULL);
  const dds_entity_t cmd_writer = dds_create_writer(participant, cmd_topic, qos, NULL);
  dds_delete_qos(qos);
  if (state_topic < 0 || cmd_topic < 0 || ack_topic < 0 || state_reader < 0 || ack_reader < 0 || cmd_writer < 0) {
    fprintf(stderr, "interop: cannot create the topics/endpoints\n");
    dds_delete(participant);
    return 2;
  }

  int rc = 0;
  /* 1. State. */
  unsigned long long last_seq = (unsigned long long)-1;
  int got = 0;
  double deadline = now_s() + 20.0;
  while (got < wanted && now_s() < deadline) {
    const int k = take_states(state_reader, vehicle, &last_seq, 1, NULL);
    got += k;
    if (k == 0) sleep_ms(5);
  }
  printf("interop: %d state samples from Fast DDS (last seq %llu), %d failed checks\n", got, last_seq, failures);
  if (got < wanted) {
    fprintf(stderr, "interop: timeout: %d of %d samples\n", got, wanted);
    rc = 2;
    goto out;
  }

  /* 2. A command the sim accepts, and its effect. */
  {
    sightline_Command cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.command_id = 0xC7C10E0000000000ull + (unsigned long long)(now_s() * 1000.0);
    cmd.target_vehicle = (char*)vehicle;
    cmd.kind = sightline_CMD_SET_GAINS;
    cmd.gains.k_z = 1.5;
    cmd.gains.k_yaw = 2.5;
    cmd.gains.k_pitch = 3.5;
    cmd.gains.k_roll = 4.5; /* a gain added with the flight laws travels too */
    cmd.scenario = "";
    int accepted = 0;
    char reason[512] = "";
    /* Until the ack writer and command reader are matched, resends cover it (bounded). */
    if (!send_command(cmd_writer, ack_reader, &cmd, vehicle, &accepted, reason, sizeof reason, 20.0)) {
      fprintf(stderr, "interop: no ack for set-gains\n");
      rc = 2;
      goto out;
    }
    printf("interop: set-gains %s%s%s\n", accepted ? "accepted" : "refused: ", accepted ? "" : reason, "");
    CHECK(accepted, "set-gains refused: %s", reason);

    sightline_Gains g = {0};
    deadline = now_s() + 10.0;
    int seen = 0;
    while (!seen && now_s() < deadline) {
      if (take_states(state_reader, vehicle, &last_seq, 0, &g) > 0)
        seen = g.k_z == 1.5 && g.k_yaw == 2.5 && g.k_pitch == 3.5 && g.k_roll == 4.5;
      else
        sleep_ms(5);
    }
    printf("interop: new gains %s in sightline/state\n", seen ? "visible" : "NOT visible");
    CHECK(seen, "gains (1.5, 2.5, 3.5, k_roll 4.5) never published");

    cmd.command_id += 1;
    cmd.gains.k_z = NAN;
    if (!send_command(cmd_writer, ack_reader, &cmd, vehicle, &accepted, reason, sizeof reason, 20.0)) {
      fprintf(stderr, "interop: no ack for the NaN gain\n");
      rc = 2;
      goto out;
    }
    printf("interop: NaN gain %s: %s\n", accepted ? "accepted" : "refused", reason);
    CHECK(!accepted && strstr(reason, "finite") != NULL, "NaN gain not refused with a reason: '%s'", reason);
  }
  if (failures) rc = 1;
out:
  dds_delete(participant);
  printf("interop: %s\n", rc == 0 ? "PASS" : "FAIL");
  return rc;
}
