// stride-rogue: a hostile participant for the wire tests (issue #16 §2, tests/reliability/
// hostile_input.sh). It writes, with raw Cyclone DDS writers that skip every check stride::bus
// makes on write, JointCommands (what the plant reads) that cycle through
//   torques over the effort limits (1e3, -1e6, 1e308), +inf, -inf and NaN torques, PD gains and
//   targets that demand far more than the limits (kp 1e12, q_des 1e6), header.seq going backwards,
//   and sim times far in the past and the future,
// at about 1 kHz for --duration seconds, and prints what it sent per kind.
//   stride-rogue --domain N [--duration S]
#include <dds/dds.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <thread>

#include "stride.h"
#include "stride/bus/bus.hpp"

namespace {

const char* option(int argc, char** argv, const char* name, const char* fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return argv[i + 1];
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  const int domain = std::atoi(option(argc, argv, "--domain", "79"));
  const double duration = std::atof(option(argc, argv, "--duration", "3"));
  // a stride participant first: it configures the domain from stride's Cyclone profile
  auto configured = stride::bus::makeParticipant(
      {.vendor = stride::bus::Vendor::kCyclone, .domain_id = domain, .name = "rogue"});
  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  const dds_entity_t topic = dds_create_topic(participant, &stride_JointCommand_desc,
                                              "stride/joint_command", nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_deadline(qos, DDS_MSECS(20));  // the table's offer; a longer one would not match
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (participant < 0 || topic < 0 || writer < 0) {
    std::fprintf(stderr, "stride-rogue: could not create the raw Cyclone writer\n");
    return 1;
  }

  constexpr int kKinds = 9;
  const char* kind_names[kKinds] = {"torque 1e3",  "torque -1e6",      "torque 1e308",
                                    "torque +inf", "torque -inf",      "torque NaN",
                                    "pd kp 1e12",  "seq backwards",    "sim time far off"};
  long sent[kKinds] = {};
  long failed = 0;
  stride_JointCommand cmd;
  const auto start = std::chrono::steady_clock::now();
  auto next = start;
  long n = 0;
  while (std::chrono::steady_clock::now() - start < std::chrono::duration<double>(duration)) {
    std::memset(&cmd, 0, sizeof cmd);
    std::strcpy(cmd.header.source_id, "rogue");
    const int kind = static_cast<int>(n % kKinds);
    cmd.header.seq = static_cast<uint64_t>(1'000'000 - n);  // always going backwards
    cmd.header.sim_time_ns = n * 1'000'000;
    cmd.header.wall_time_ns = 0;
    for (int j = 0; j < 18; ++j) {
      double& tau = cmd.torque[j];
      switch (kind) {
        case 0: tau = 1e3; break;
        case 1: tau = -1e6; break;
        case 2: tau = 1e308; break;
        case 3: tau = std::numeric_limits<double>::infinity(); break;
        case 4: tau = -std::numeric_limits<double>::infinity(); break;
        case 5: tau = std::numeric_limits<double>::quiet_NaN(); break;
        case 6:
          cmd.pd_enabled = true;
          cmd.kp[j] = 1e12;
          cmd.kd[j] = 1e9;
          cmd.q_des[j] = (j % 2 ? 1e6 : -1e6);
          break;
        case 7: tau = (j % 2 ? 500.0 : -500.0); break;
        case 8:
          tau = 300.0;
          cmd.header.sim_time_ns = (n % 2 ? 1 : -1) * 4'000'000'000'000'000'000LL;
          break;
      }
    }
    if (dds_write(writer, &cmd) == DDS_RETCODE_OK) {
      ++sent[kind];
    } else {
      ++failed;
    }
    ++n;
    next += std::chrono::microseconds(1000);
    std::this_thread::sleep_until(next);
  }
  for (int k = 0; k < kKinds; ++k) std::printf("stride-rogue: sent %ld x %s\n", sent[k], kind_names[k]);
  std::printf("stride-rogue: %ld writes refused by Cyclone\n", failed);
  dds_delete(participant);
  return 0;
}
