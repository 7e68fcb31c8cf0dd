// How the options given with --resume combine with the stored run (resume.hpp): extensions
// accepted, contradictions refused naming the option and the stored value, stored texts of
// earlier versions read back.

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gran/formats/error.hpp"
#include "gran/sim/options.hpp"
#include "gran/sim/resume.hpp"

namespace gran::sim {
namespace {

SimConfig stored_sample() {
  SimConfig c;
  c.particles = 600;
  c.packing = 0.5;
  c.seed = 42;
  c.frames = 50;
  c.output = "run.h5";
  return c;
}

ResumeRequest request_with(const SimConfig& given, std::vector<std::string> options) {
  return {"run.h5", given, std::move(options)};
}

/// The message of the std::invalid_argument the merge throws, or "" if it does not throw.
std::string refusal(const SimConfig& stored, const ResumeRequest& request) {
  try {
    (void)merge_resume_options(stored, request);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

std::vector<std::string> run_option_names() {
  SimConfig c;
  CLI::App app;
  std::vector<std::string> names;
  for (const CLI::Option* option : add_run_options(app, c)) names.push_back(option->get_name());
  return names;
}

TEST(ResumeOptions, EveryRunOptionRepeatingItsStoredValueIsAccepted) {
  const SimConfig stored = stored_sample();
  SimConfig given = stored;
  const std::vector<std::string> names = run_option_names();
  ASSERT_GT(names.size(), 20U);
  for (const std::string& name : names) {
    if (name == "--overwrite") continue;  // never with --resume (below)
    EXPECT_EQ(refusal(stored, request_with(given, {name})), "") << name;
  }
}

TEST(ResumeOptions, ContradictionsAreRefusedNamingTheOptionAndTheStoredValue) {
  const SimConfig stored = stored_sample();
  using Change = std::function<void(SimConfig&)>;
  const std::vector<std::tuple<std::string, Change, std::string>> cases = {
      {"--particles", [](SimConfig& c) { c.particles = 601; },
       "--particles 601: the run in run.h5 has --particles 600"},
      {"--box", [](SimConfig& c) { c.box = 20.0; },
       "--box 20: the run in run.h5 was set up without --box"},
      {"--packing", [](SimConfig& c) { c.packing = 0.4; },
       "--packing 0.4: the run in run.h5 has --packing 0.5"},
      {"--seed", [](SimConfig& c) { c.seed = 7; }, "--seed 7: the run in run.h5 has --seed 42"},
      {"--restitution", [](SimConfig& c) { c.restitution = "elastic"; }, "has --restitution paper"},
      {"--epsilon", [](SimConfig& c) { c.epsilon = 0.9; }, "has --epsilon 0.7"},
      {"--forcing", [](SimConfig& c) { c.forcing.model = "white-noise"; }, "has --forcing none"},
      {"--kick", [](SimConfig& c) { c.forcing.kick = 0.1; }, "set up without --kick"},
      {"--frame-interval", [](SimConfig& c) { c.frame_interval = 0.5; }, "has --frame-interval 1"},
      {"--equilibrate", [](SimConfig& c) { c.equilibrate = 10; }, "has --equilibrate 100"},
      {"--initial-temperature", [](SimConfig& c) { c.initial_temperature = 2; },
       "has --initial-temperature 1"},
      {"--collision-log", [](SimConfig& c) { c.collision_log = "all"; },
       "has --collision-log auto"},
      {"--redraw-probability", [](SimConfig& c) { c.forcing.redraw_probability = 0.5; },
       "has --redraw-probability 1"},
      {"--bath-particles", [](SimConfig& c) { c.forcing.bath_particles = 3; },
       "has --bath-particles 1"},
  };
  for (const auto& [name, change, expected] : cases) {
    SimConfig given = stored;
    change(given);
    const std::string message = refusal(stored, request_with(given, {name}));
    EXPECT_NE(message.find(expected), std::string::npos) << name << ": " << message;
    EXPECT_NE(message.find("leave " + name + " out"), std::string::npos) << message;
    // The same value, not given, is no contradiction: only what the user asked for counts.
    EXPECT_EQ(refusal(stored, request_with(given, {})), "") << name;
  }
  SimConfig elsewhere = stored;
  elsewhere.output = "other.h5";
  EXPECT_NE(refusal(stored, request_with(elsewhere, {"--output"})).find("-o other.h5"),
            std::string::npos);
  EXPECT_NE(refusal(stored, request_with(stored, {"--overwrite"})).find("--overwrite"),
            std::string::npos);
}

TEST(ResumeOptions, AStopReplacesTheStoredOneAndOverlapChecksAdd) {
  const SimConfig stored = stored_sample();
  SimConfig given;  // defaults, as parsed from "--resume run.h5 --collisions-per-particle 80"
  given.collisions_per_particle = 80;
  given.check_overlaps = true;
  given.command_line = "gran-sim --resume run.h5 --collisions-per-particle 80";
  const SimConfig merged = merge_resume_options(
      stored, request_with(given, {"--collisions-per-particle", "--check-overlaps"}));
  EXPECT_EQ(merged.frames, 0);
  EXPECT_EQ(merged.collisions_per_particle, 80.0);
  EXPECT_TRUE(merged.check_overlaps);
  EXPECT_EQ(merged.command_line, given.command_line);
  EXPECT_EQ(merged.particles, 600);
  EXPECT_EQ(merged.seed, 42U);
  EXPECT_EQ(merged.output, "run.h5");
  // Without a stop, the stored one stays (and given defaults change nothing).
  const SimConfig kept = merge_resume_options(stored, request_with(given, {}));
  EXPECT_EQ(kept.frames, 50);
  EXPECT_EQ(kept.collisions_per_particle, 0.0);
  EXPECT_FALSE(kept.check_overlaps);
}

TEST(ResumeOptions, StoredTextsOfEarlierVersionsAreReadAsWritten) {
  // As gran-sim wrote it before the new-run checks: an empty --box, --frames 0 and --seed -1
  // (which those versions took as 2^64 - 1).
  const std::string text =
      "particles=100\nbox=\"\"\npacking=0.5\nrestitution=\"paper\"\nfrequency=3\nframes=0\n"
      "duration=\"\"\nseed=-1\nresume=\"\"\nquiet=true\n";
  const SimConfig c = parse_stored_config(text, "old.h5");
  EXPECT_EQ(c.particles, 100);
  EXPECT_EQ(c.box, 0.0);
  EXPECT_EQ(c.frames, 0);
  EXPECT_EQ(c.seed, ~std::uint64_t{0});
  // An accelerated run stored before --redraw-probability redrew both partners always.
  const SimConfig accelerated =
      parse_stored_config("particles=100\nforcing=\"accelerated\"\nacceleration=0.5\n", "old.h5");
  EXPECT_EQ(accelerated.forcing.redraw_probability, 1.0);
  EXPECT_EQ(parse_stored_config("forcing=\"accelerated\"\nacceleration=0.5\n"
                                "redraw-probability=0.25\n",
                                "new.h5")
                .forcing.redraw_probability,
            0.25);
  // A seed past 2^64 (a damaged text) is read as the CLI11 in use reads it or refused as a bad
  // file, never another exception.
  try {
    (void)parse_stored_config("seed=-99999999999999999999\n", "old.h5");
  } catch (const formats::FormatError&) {
  }
  // Anything the table cannot read is a bad file, named.
  try {
    (void)parse_stored_config("packing=\"dense\"\n", "old.h5");
    ADD_FAILURE() << "no error";
  } catch (const formats::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("old.h5: /parameters/config: "), std::string::npos)
        << e.what();
  }
}

TEST(ResumeOptions, TheLatestCompleteStopIsTheStoredOne) {
  formats::Parameters p = {{"stop/frames", std::int64_t{5}}, {"stop/collisions_per_particle", 0.0}};
  StoredStop stop = latest_stop(p, "f.h5");
  EXPECT_EQ(stop.frames, 5);
  p["resume/1/stop/frames"] = std::int64_t{0};
  p["resume/1/stop/collisions_per_particle"] = 4.0;
  p["resume/2/first_frame"] = std::int64_t{9};  // killed while writing its record
  stop = latest_stop(p, "f.h5");
  EXPECT_EQ(stop.frames, 0);
  EXPECT_EQ(stop.collisions_per_particle, 4.0);
  EXPECT_THROW((void)latest_stop({}, "f.h5"), formats::FormatError);
}

}  // namespace
}  // namespace gran::sim
