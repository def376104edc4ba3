// The DDS domain ids that stride's tests and benchmarks use: the one place where they are
// allocated (the table in docs/bus.md mirrors it). Tests that ctest runs in parallel (-j2 on CI)
// must never share a domain, or one test's participants, matches and samples leak into another's
// assertions. Each test area owns one range; inside its range an area gives each test (each
// process pair) a fixed domain, so a test never depends on a pid or on chance. The in-process
// vendor does not cross processes, so inproc tests need no domain from here.
#pragma once

namespace stride::bus::test_domains {

// [first, last], inclusive; all within [0, kMaxDomainId = 232].
struct DomainRange {
  int first;
  int last;
  [[nodiscard]] constexpr bool contains(int domain) const {
    return first <= domain && domain <= last;
  }
};

inline constexpr DomainRange kInteractive{0, 9};    // launch.sh/run.sh default 0, manual runs
inline constexpr DomainRange kConformance{10, 69};  // tests/conformance pair cases (CMake: 10..67)
inline constexpr DomainRange kReliability{70, 79};  // mixes of 3+ participants, hostile input,
                                                    // kill/restart (tests/reliability, #16)
inline constexpr DomainRange kSecurity{80, 89};     // DDS Security (tests/security, #17)
inline constexpr DomainRange kConformanceTools{90, 99};  // contract demo 90/91, netns interop 98
inline constexpr DomainRange kBusUnit{100, 129};         // tests/common/bus
inline constexpr DomainRange kBusFaults{130, 134};       // the link-fault layer (#14)
inline constexpr DomainRange kBusShm{135, 139};          // shared-memory transport (#18)
inline constexpr DomainRange kRemote{140, 149};      // remote MPC, fault sweeps (tests/remote, #14)
inline constexpr DomainRange kPlant{150, 169};       // tests/plant
inline constexpr DomainRange kWbc{170, 189};         // tests/services/wbc
inline constexpr DomainRange kMpc{190, 199};         // tests/services/mpc
inline constexpr DomainRange kPerception{200, 204};  // tests/services/perception
inline constexpr DomainRange kPlanners{205, 209};    // tests/services/planners
inline constexpr DomainRange kCampaign{210, 214};    // stride-campaign tests
inline constexpr DomainRange kIntegration{215, 222};  // tests/integration (full-body walking)
inline constexpr DomainRange kBench{223, 232};        // tests/bench (bus latency: 223)

// Fixed domains inside kBusUnit and kConformance (one test, or one process pair, each).
inline constexpr int kTestBus = 100;            // test_bus: 100, 101 (domain isolation)
inline constexpr int kTestBadInput = 110;       // test_bus_bad_input: 110..112
inline constexpr int kTestNoAlloc = 120;        // test_bus_no_alloc
inline constexpr int kTestLocalDeadline = 121;  // test_bus_local_deadline
inline constexpr int kTestStrideTopic = 125;  // test_stride_topic.sh (a shell script: keep in step)
inline constexpr int kTestContractDemoFast = 90;     // test_contract_demo, Fast DDS
inline constexpr int kTestContractDemoCyclone = 91;  // test_contract_demo, Cyclone DDS
inline constexpr int kTestNetnsInterop = 98;         // test_netns_interop (CMake argument)
inline constexpr int kBenchBusLatency = 223;         // stride-bench-bus-latency default
// tests/reliability (shell scripts and CMake arguments: keep in step)
inline constexpr int kTestSharedMulticast = 70;  // Fast DDS writer + two Cyclone readers, canary
inline constexpr int kTestMixFirst = 71;         // the eight plant/mpc/wbc vendor mixes: 71..78
inline constexpr int kTestRogue = 79;            // the rogue participant (hostile input)
// services killed mid-walk (tests/integration/test_service_kill.cpp, #16 §1): 185, 186 of kWbc;
// 187..189 and 165..169 (kPlant) are kept for more kill cases
inline constexpr int kTestServiceKillFirst = 185;
// shared memory (tests/conformance/shm, CMake arguments: keep in step)
inline constexpr int kTestShmConformance = 136;  // conformance_shm.* (and 137 for `domains`)
inline constexpr int kTestShmNoLoss = 138;       // shm_no_loss.*

static_assert(kBusUnit.contains(kTestBus + 1) && kBusUnit.contains(kTestBadInput + 2) &&
              kBusUnit.contains(kTestNoAlloc) && kBusUnit.contains(kTestStrideTopic) &&
              kBusUnit.contains(kTestLocalDeadline));
static_assert(kConformanceTools.contains(kTestContractDemoFast) &&
              kConformanceTools.contains(kTestContractDemoCyclone) &&
              kConformanceTools.contains(kTestNetnsInterop));
static_assert(kBench.contains(kBenchBusLatency));
static_assert(kReliability.contains(kTestSharedMulticast) &&
              kReliability.contains(kTestMixFirst + 7) && kReliability.contains(kTestRogue) &&
              kTestMixFirst + 7 < kTestRogue);
static_assert(kWbc.contains(kTestServiceKillFirst) && kWbc.contains(kTestServiceKillFirst + 1));
static_assert(kBusShm.contains(kTestShmConformance + 1) && kBusShm.contains(kTestShmNoLoss));

}  // namespace stride::bus::test_domains
