// Writes one serialised Command per kind (and one per law) into DIR: the seed corpus of
// command_cdr_fuzz, produced by the real type support, so the fuzzer starts from valid samples.
//   make_command_seeds DIR
#include <cstdio>
#include <string>
#include <vector>

#include "core/run/command.hpp"
#include "dds/convert.hpp"
#include "sightlinePubSubTypes.h"

int main(int argc, char** argv) {
  using namespace sightline;
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_command_seeds DIR\n");
    return 2;
  }
  std::vector<CommandBody> bodies = {
      SetGains{Gains{1, 2, 3}}, SetTask{Task{Vec3(1, 2, 3), 0.7}}, ResetNamed{"vertical-kick"},
      ResetNamed{"scenarios/collision.yaml"}, Pause{}, Resume{}, StepOnce{17}, SetSpeed{2.5},
      ApplyKick{Kick{Vec3(0, 0, 0.2), Vec3(0, 0.1, 0)}},
      SetDisturbance{Disturbance{Vec3(0.3, 0, 0), Vec3(0, 0.2, 0), 4.0}}};
  for (LawKind k : kAllLaws) bodies.push_back(SetLaw{k});
  wire::CommandPubSubType type;
  int n = 0;
  for (const CommandBody& b : bodies) {
    wire::Command c = net::to_wire(b, 1000 + n, "sim0");
    eprosima::fastrtps::rtps::SerializedPayload_t p(type.getSerializedSizeProvider(&c)());
    if (!type.serialize(&c, &p)) return 1;
    const std::string path = std::string(argv[1]) + "/seed-" + std::to_string(n++);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f || std::fwrite(p.data, 1, p.length, f) != p.length || std::fclose(f) != 0) return 1;
  }
  std::printf("%d command seeds in %s\n", n, argv[1]);
  return 0;
}
