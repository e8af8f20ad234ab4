// The staged calibration commands end to end through the real CLI, in one data folder:
// babble -> fit -> record two human demos (the sim operator grasping an object) -> replay ->
// finetune -> evaluate, then the catalog rows they left, bad input and Ctrl-C.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>

#include "core/catalog/catalog.hpp"
#include "tests/app/support/cli_run.hpp"

namespace fs = std::filesystem;
using seedumi::Catalog;
using seedumi::EpisodeKind;
using seedumi::EpisodeStatus;
using namespace seedumi::cli_test;

namespace {

fs::path data_dir() {
  static const fs::path dir =
      fs::temp_directory_path() / ("seedumi-stages-" + std::to_string(::getpid()));
  return dir;
}

RunResult cli(const std::string& args) {
  return run_cli(data_dir(), args);
}

// Recorded once for the whole suite (the stages build on each other).
struct Pipeline {
  std::string babbling, p_minus, p_plus, p_plus_all;
  // Episodes per kind (complete) before and after `calibrate all`.
  std::map<EpisodeKind, std::size_t> before_all, after_all;
  std::vector<std::string> humans, replays;
  nlohmann::json fit, finetune, evaluate;
  RunResult finetune_without_replays;  // before any replay exists
};

Catalog catalog() {
  return Catalog(data_dir() / "catalog.sqlite");
}

std::map<EpisodeKind, std::size_t> episodes_by_kind() {
  std::map<EpisodeKind, std::size_t> n;
  for (const EpisodeKind kind :
       {EpisodeKind::Babbling, EpisodeKind::HumanDemo, EpisodeKind::RobotReplay}) {
    seedumi::EpisodeFilter f;
    f.kind = kind;
    f.status = EpisodeStatus::Complete;
    n[kind] = catalog().count_episodes(f);
  }
  return n;
}

// The stages build on each other, so they run once, in order, in one data folder.
Pipeline run_pipeline() {
  fs::remove_all(data_dir());
  Pipeline p;
  p.babbling = json_of(cli("calibrate babble --rig sim --json"))["episode_uid"];
  p.fit = json_of(cli("calibrate fit --babbling " + p.babbling + " --epochs 2 --json"));
  p.p_minus = p.fit["uid"];
  p.finetune_without_replays = cli("calibrate finetune --mapping " + p.p_minus);
  for (const std::string object : {"rubber_ball", "rigid_block"}) {
    const auto rec =
        json_of(cli("--json record --rig '" + sim_grasp_rig(object) +
                    "' --kind human_demo --object " + object + " --seconds 4 --no-video"));
    p.humans.push_back(rec["episodes"][0]["uid"]);
  }
  const auto replay = json_of(cli("calibrate replay --json --mapping " + p.p_minus + " " +
                                  p.humans[0] + " " + p.humans[1]));
  for (const auto& uid : replay["replay_uids"]) p.replays.push_back(uid);
  p.finetune = json_of(cli("calibrate finetune --mapping " + p.p_minus + " --babbling " +
                           p.babbling + " --epochs 1 --g-epochs 3 --json"));
  p.p_plus = p.finetune["uid"];
  p.evaluate = json_of(cli("calibrate evaluate --json --mapping " + p.p_minus + " " + p.p_plus +
                           " --polynomial-of " + p.p_minus + " --episodes " + p.humans[0] + " " +
                           p.humans[1]));
  // The one-shot pipeline into the same catalog: its mapping must look like the stages' ones.
  p.before_all = episodes_by_kind();
  p.p_plus_all = json_of(cli("calibrate all --rig sim --scale tiny --save --json"))["saved"]["uid"];
  p.after_all = episodes_by_kind();
  return p;
}

void remove_data() {
  fs::remove_all(data_dir());
  fs::remove(data_dir().string() + ".stderr");
}

void BabbleAndFitLeaveABabblingEpisodeAndAPMinusMapping(const Pipeline& p) {
  Catalog c = catalog();
  const auto e = c.get_episode(p.babbling);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, EpisodeKind::Babbling);
  EXPECT_EQ(e->status, EpisodeStatus::Complete);
  const auto m = c.get_mapping(p.p_minus);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->kind, "p_minus");
  EXPECT_TRUE(fs::is_regular_file(data_dir() / m->relative_path / "model.pt"));
  EXPECT_TRUE(fs::is_regular_file(data_dir() / m->relative_path / "polynomial.json"));
  const auto meta =
      nlohmann::json::parse(read_all(data_dir() / m->relative_path / "metadata.json"));
  EXPECT_EQ(meta["training_episodes"], nlohmann::json::array({p.babbling}));
  EXPECT_GT(p.fit["training_rows"].get<std::size_t>(), 10000U);
}

void ReplaysRecordTheCatalogMapping(const Pipeline& p) {
  ASSERT_EQ(p.replays.size(), 2U);
  Catalog c = catalog();
  for (std::size_t i = 0; i < 2; ++i) {
    const auto r = c.get_episode(p.replays[i]);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->kind, EpisodeKind::RobotReplay);
    EXPECT_EQ(r->mapping_uid, p.p_minus);
    const auto link = c.source_of(p.replays[i]);
    ASSERT_TRUE(link);
    EXPECT_EQ(link->human_uid, p.humans[i]);
  }
}

void FinetuneStoresAPPlusChildOfTheMapping(const Pipeline& p) {
  Catalog c = catalog();
  const auto m = c.get_mapping(p.p_plus);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->kind, "p_plus");
  EXPECT_EQ(m->parent_uid, p.p_minus);
  EXPECT_EQ(p.finetune["replay_uids"].size(), 2U);
  const auto metrics = nlohmann::json::parse(m->metrics_json);
  EXPECT_EQ(metrics["parent_uid"], p.p_minus);
  EXPECT_GT(p.finetune["paired_rows"].get<std::size_t>(), 6000U);
}

void EvaluateScoresEveryMappingFreeAndContact(const Pipeline& p) {
  const auto& scores = p.evaluate["scores"];
  ASSERT_EQ(scores.size(), 3U) << p.evaluate.dump(2);
  EXPECT_EQ(scores[2]["name"], p.p_minus + ".polynomial");
  for (const auto& s : scores) {
    EXPECT_EQ(s["replay_uids"].size(), 2U);
    // The grasps touch the object: there are contact rows, and free ones.
    EXPECT_GT(s["contact_rows"].get<std::size_t>(), 100U);
    EXPECT_LT(s["contact_rows"].get<std::size_t>(), s["rows"].get<std::size_t>());
    const auto& m = s["metrics"];
    EXPECT_EQ(m["contact"]["joints"].size(), 20U);
    EXPECT_GT(m["all"]["overall"]["rmse_rad"].get<double>(), 0.0);
    EXPECT_LT(m["free_space"]["overall"]["rmse_rad"].get<double>(), 0.1);
    // These demos (seedumi record) carry no human-side ground truth: the effort rule runs on the
    // first mapping's replay only, so every mapping is scored on the same contact rows.
    EXPECT_EQ(s["contact_rows"], scores[0]["contact_rows"]) << s["name"];
    EXPECT_EQ(s["hold_rows"], scores[0]["hold_rows"]) << s["name"];
    EXPECT_TRUE(m.contains("hold") && m.contains("moving") && m.contains("contact_excess"));
    EXPECT_EQ(s["per_object"].size(), 2U) << s["name"];
  }
  const std::string source = p.evaluate["contact_source"].get<std::string>();
  EXPECT_NE(source.find("on 0 of 2 episodes"), std::string::npos) << source;
  EXPECT_NE(source.find("FIRST mapping's replay"), std::string::npos) << source;
  // P+ was fine-tuned from P- and both were scored: one verdict, P+ against its parent.
  ASSERT_EQ(p.evaluate["verdicts"].size(), 1U) << p.evaluate["verdicts"].dump(2);
  EXPECT_EQ(p.evaluate["verdicts"][0]["p_plus"], p.p_plus);
  EXPECT_EQ(p.evaluate["verdicts"][0]["p_minus"], p.p_minus);
  EXPECT_TRUE(p.evaluate["verdicts"][0].contains("failed_objects"));
}

// `calibrate all` runs the same stages over the catalog: it records its babbling run, the sim
// operator's demos (5 objects x 1 training + 1 validation + 1 test grasp at tiny scale) and its
// replays (the 5 training demos through P-, then the 5 validation and the 5 test ones each
// through P-, P+, the polynomial and the three baselines), and P+'s provenance names them.
void CalibrateAllRecordsItsEpisodesInTheCatalog(const Pipeline& p) {
  EXPECT_EQ(p.after_all.at(EpisodeKind::Babbling) - p.before_all.at(EpisodeKind::Babbling), 1U);
  EXPECT_EQ(p.after_all.at(EpisodeKind::HumanDemo) - p.before_all.at(EpisodeKind::HumanDemo), 15U);
  EXPECT_EQ(p.after_all.at(EpisodeKind::RobotReplay) - p.before_all.at(EpisodeKind::RobotReplay),
            65U);
  Catalog c = catalog();
  const auto m = c.get_mapping(p.p_plus_all);
  ASSERT_TRUE(m);
  const auto meta =
      nlohmann::json::parse(read_all(data_dir() / m->relative_path / "metadata.json"));
  const auto& episodes = meta["training_episodes"];
  ASSERT_EQ(episodes.size(), 1U + 5U + 5U) << meta.dump(2);  // babbling, demos, replays
  EXPECT_EQ(c.get_episode(episodes[0].get<std::string>())->kind, EpisodeKind::Babbling);
  for (std::size_t i = 1; i < 6; ++i)
    EXPECT_EQ(c.get_episode(episodes[i].get<std::string>())->kind, EpisodeKind::HumanDemo);
  for (std::size_t i = 6; i < 11; ++i) {
    const std::string uid = episodes[i].get<std::string>();
    EXPECT_EQ(c.get_episode(uid)->kind, EpisodeKind::RobotReplay);
    ASSERT_TRUE(c.source_of(uid)) << uid;
  }
  // Its models in progress are no catalog mappings: only the stages' two and the saved one.
  EXPECT_EQ(c.mappings().size(), 3U);
}

std::set<std::string> files_of(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.insert(e.path().filename().string());
  return names;
}

// `calibrate fit`, `calibrate finetune` and `calibrate all` write through the one mapping writer:
// the same files, and report.json with the same provenance keys (the wizard's Accept is compared
// with `calibrate all` in tst_wizard_accept).
void EveryMakerWritesTheSameFilesAndProvenance(const Pipeline& p) {
  Catalog c = catalog();
  const std::vector<std::pair<std::string, std::string>> made{{p.p_minus, "calibrate fit"},
                                                              {p.p_plus, "calibrate finetune"},
                                                              {p.p_plus_all, "calibrate all"}};
  std::optional<std::set<std::string>> files, keys;
  for (const auto& [uid, maker] : made) {
    const auto m = c.get_mapping(uid);
    ASSERT_TRUE(m) << uid;
    const fs::path folder = data_dir() / m->relative_path;
    const auto report = nlohmann::json::parse(read_all(folder / "report.json"));
    std::set<std::string> k;
    for (const auto& [key, value] : report.items()) k.insert(key);
    EXPECT_EQ(report["made_by"], maker);
    EXPECT_EQ(report["uid"], uid);
    EXPECT_FALSE(report["git_revision"].get<std::string>().empty());
    if (!files) {
      files = files_of(folder);
      keys = k;
      EXPECT_EQ(*files, (std::set<std::string>{"metadata.json", "model.pt", "polynomial.json",
                                               "report.json"}));
      continue;
    }
    EXPECT_EQ(files_of(folder), *files) << maker;
    EXPECT_EQ(k, *keys) << maker;
  }
}

void BadInputIsRefusedClearly(const Pipeline& p) {
  auto r = cli("calibrate fit --babbling ep-nope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no episode 'ep-nope'"), std::string::npos) << r.err;
  r = cli("calibrate fit --babbling " + p.humans[0]);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is a human_demo episode, not babbling"), std::string::npos) << r.err;
  r = cli("calibrate finetune --mapping map-nope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no mapping 'map-nope'"), std::string::npos) << r.err;
  // Before the replays, P- had driven none.
  r = p.finetune_without_replays;
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("drove no complete robot_replay"), std::string::npos) << r.err;
  r = cli("calibrate evaluate --mapping " + p.p_minus + " --episodes " + p.babbling);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("only human_demo episodes"), std::string::npos) << r.err;
  // A mapping built for K=4 through a rig that builds K=2.
  r = cli("calibrate replay --history-k 2 --mapping " + p.p_minus + " " + p.humans[0]);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("K"), std::string::npos) << r.err;
  // A polynomial degree the baseline cannot take: refused before any training.
  r = cli("calibrate fit --babbling " + p.babbling + " --polynomial-degree 13");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--polynomial-degree 13 is out of range"), std::string::npos) << r.err;
  r = cli("calibrate all --rig sim --scale tiny --polynomial-degree 13");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("polynomial_degree 13 is out of range"), std::string::npos) << r.err;
  // A babbling run too short to move every joint: refused, nothing recorded.
  const std::size_t before = catalog().count_episodes();
  r = cli("calibrate babble --seconds 2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("degenerate babbling run"), std::string::npos) << r.err;
  EXPECT_EQ(catalog().count_episodes(), before);
}

}  // namespace

// One test, so that ctest (a process per test) runs the pipeline once.
TEST(CliCalibrateStages, BabbleFitReplayFinetuneEvaluateThenBadInput) {
  const Pipeline p = run_pipeline();
  BabbleAndFitLeaveABabblingEpisodeAndAPMinusMapping(p);
  ReplaysRecordTheCatalogMapping(p);
  FinetuneStoresAPPlusChildOfTheMapping(p);
  EvaluateScoresEveryMappingFreeAndContact(p);
  CalibrateAllRecordsItsEpisodesInTheCatalog(p);
  EveryMakerWritesTheSameFilesAndProvenance(p);
  BadInputIsRefusedClearly(p);
  remove_data();
}

TEST(CliCalibrateStages, CtrlCCancelsBabblingAndRegistersNothing) {
  remove_data();
  const fs::path log = data_dir().string() + ".babble.log";
  const pid_t pid = spawn_cli(data_dir(), {"calibrate", "babble"}, log);
  wait_for_log(log, "babbling 20000/", std::chrono::seconds(60), std::chrono::milliseconds(20));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << read_all(log);
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_all(log);
  seedumi::EpisodeFilter f;
  f.kind = EpisodeKind::Babbling;
  f.status = EpisodeStatus::Complete;
  EXPECT_EQ(catalog().count_episodes(f), 0U);
  fs::remove(log);
  remove_data();
}
