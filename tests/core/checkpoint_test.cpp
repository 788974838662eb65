// Checkpoints (core/checkpoint.h): the container and the fingerprint.
//  - serialize → parse gives back every item, count and value bit for bit (NaN payloads aside:
//    the tallies hold none), and the bytes of equal data are equal;
//  - every truncation (each prefix of a real checkpoint), a flipped bit anywhere, bad magic and a
//    foreign format are refused with an InputError naming the file, never half-read;
//  - a resume is refused, naming the item, when the seed, the command line, the version or an
//    input file's content changed, or when the resumed run did not read an input file the
//    checkpointed one read; an unchanged one is accepted and its entries are handed back in order.
#include "core/checkpoint.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/error.h"
#include "test_scratch.h"

namespace stray {
namespace {

namespace fs = std::filesystem;

CheckpointData sample_data() {
  CheckpointData d;
  d.items = {{"version", "0.1.0"}, {"seed", "7"}, {"command", "pst --rays 10"}, {"input a.obj", "fnv1a64 1, 3 bytes"}};
  d.entries.push_back({512, false, {3, 29}, {1.0, -0.0, 1e-300, std::numeric_limits<double>::denorm_min(), 0.1 + 0.2}});
  d.entries.push_back({7, true, {}, {}});
  return d;
}

TEST(CheckpointFile, RoundTripsBitForBit) {
  const CheckpointData d = sample_data();
  const std::string bytes = serialize_checkpoint(d);
  const CheckpointData back = parse_checkpoint(bytes, "x.ckpt");
  EXPECT_EQ(back.items, d.items);
  ASSERT_EQ(back.entries.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.entries[i].blocks_done, d.entries[i].blocks_done);
    EXPECT_EQ(back.entries[i].complete, d.entries[i].complete);
    EXPECT_EQ(back.entries[i].counts, d.entries[i].counts);
    ASSERT_EQ(back.entries[i].values.size(), d.entries[i].values.size());
    for (std::size_t k = 0; k < d.entries[i].values.size(); ++k)
      EXPECT_EQ(std::signbit(back.entries[i].values[k]), std::signbit(d.entries[i].values[k]));
  }
  EXPECT_EQ(back.entries[0].values, d.entries[0].values);
  EXPECT_EQ(serialize_checkpoint(back), bytes);
}

TEST(CheckpointFile, EveryTruncationAndEveryFlippedByteIsRefused) {
  const std::string bytes = serialize_checkpoint(sample_data());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    try {
      parse_checkpoint(std::string_view(bytes).substr(0, n), "cut.ckpt");
      ADD_FAILURE() << "a checkpoint cut to " << n << " of " << bytes.size() << " bytes was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("cut.ckpt"), std::string::npos) << e.what();
    }
  }
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    std::string bad = bytes;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    EXPECT_THROW(parse_checkpoint(bad, "flip.ckpt"), InputError) << "byte " << at;
  }
  EXPECT_THROW(parse_checkpoint(bytes + "x", "long.ckpt"), InputError);
}

TEST(CheckpointFile, ALengthThatPassesTheChecksumCannotAskForMoreThanTheFileHolds) {
  // A crafted file: valid checksum, but an item count of 2^60. It must be refused by its length,
  // before anything is allocated for it.
  std::string body = "STRAYCKP";
  const std::uint32_t format = kCheckpointFormat;
  body.append(reinterpret_cast<const char*>(&format), 4);
  const std::uint64_t huge = std::uint64_t{1} << 60;
  body.append(reinterpret_cast<const char*>(&huge), 8);
  const std::uint64_t sum = fnv1a64(body);
  body.append(reinterpret_cast<const char*>(&sum), 8);
  try {
    parse_checkpoint(body, "huge.ckpt");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("announces"), std::string::npos) << e.what();
  }
}

struct Session {
  fs::path dir = stray::testing::scratch_dir("checkpoint");
  fs::path file = dir / "run.ckpt";
  fs::path input = dir / "mesh.obj";
  CheckpointSettings settings(bool resume) const {
    CheckpointSettings s;
    s.write_path = file;
    if (resume) s.resume_path = file;
    s.every_seconds = 1e9;
    s.command = "pst --baffle mesh.obj";
    s.seed = 3;
    s.version = "test";
    return s;
  }
  // A command that reads the input and makes two block runs, saving `values` in each, and starts
  // a third that is stopped before its first chunk is saved.
  void first_run() const {
    begin_checkpoints(settings(false));
    note_input_file(input);
    for (int k = 0; k < 2; ++k) {
      const CheckpointedRun run;
      EXPECT_TRUE(run.active());
      EXPECT_EQ(run.resumed(), nullptr);
      run.save({static_cast<std::uint64_t>(10 + k), k == 0, {1, 1}, {0.25 * k}});
    }
    const CheckpointedRun stopped;
    EXPECT_TRUE(stopped.active());
    ASSERT_TRUE(write_checkpoint_on_stop());
    abandon_checkpoints();
  }
  ~Session() { abandon_checkpoints(); }
};

TEST(CheckpointSession, AResumeGetsTheEntriesBackInTheOrderOfTheRuns) {
  Session s;
  stray::testing::write_text(s.input, "v 0 0 0\n");
  s.first_run();
  EXPECT_FALSE(checkpoints_open());
  const CheckpointData written = read_checkpoint(s.file);
  EXPECT_EQ(written.items.at("seed"), "3");
  EXPECT_EQ(written.items.count("input " + s.input.string()), 1u);

  begin_checkpoints(s.settings(true));
  note_input_file(s.input);
  for (int k = 0; k < 2; ++k) {
    const CheckpointedRun run;
    ASSERT_NE(run.resumed(), nullptr);
    EXPECT_EQ(run.resumed()->blocks_done, 10u + k);
    EXPECT_EQ(run.resumed()->complete, k == 0);
    EXPECT_EQ(run.resumed()->values, std::vector<double>{0.25 * k});
  }
  const CheckpointedRun third;  // stopped before its first chunk: starts afresh
  EXPECT_EQ(third.resumed(), nullptr);
  const CheckpointedRun fourth;  // a run the checkpoint does not hold starts afresh
  EXPECT_EQ(fourth.resumed(), nullptr);
  EXPECT_NO_THROW(end_checkpoints());
}

TEST(CheckpointSession, AChangedSeedCommandOrVersionIsRefusedByName) {
  Session s;
  stray::testing::write_text(s.input, "v 0 0 0\n");
  s.first_run();
  for (const char* what : {"seed", "command", "version"}) {
    CheckpointSettings changed = s.settings(true);
    if (std::string(what) == "seed") changed.seed = 4;
    if (std::string(what) == "command") changed.command += " --rays 5";
    if (std::string(what) == "version") changed.version = "other";
    try {
      begin_checkpoints(changed);
      ADD_FAILURE() << what << ": accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("the ") + what + " changed"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(s.file.string()), std::string::npos) << e.what();
    }
    EXPECT_FALSE(checkpoints_open());
  }
}

TEST(CheckpointSession, AChangedOrUnreadInputFileIsRefusedByName) {
  Session s;
  stray::testing::write_text(s.input, "v 0 0 0\n");
  s.first_run();
  const std::string before = stray::testing::read_text(s.file);
  stray::testing::write_text(s.input, "v 0 0 1\n");  // same size, other content
  begin_checkpoints(s.settings(true));
  try {
    note_input_file(s.input);
    ADD_FAILURE() << "a changed input was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("input file " + s.input.string() + " changed"), std::string::npos)
        << e.what();
  }
  abandon_checkpoints();
  EXPECT_EQ(stray::testing::read_text(s.file), before);  // a refused resume writes nothing

  stray::testing::write_text(s.input, "v 0 0 0\n");
  begin_checkpoints(s.settings(true));  // a run that never reads the input
  try {
    end_checkpoints();
    ADD_FAILURE() << "a run without the checkpoint's input was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("was read by the checkpointed run"), std::string::npos) << e.what();
  }
}

TEST(CheckpointSession, AMissingOrForeignFileIsRefused) {
  Session s;
  CheckpointSettings settings = s.settings(true);
  EXPECT_THROW(begin_checkpoints(settings), InputError);  // not written yet
  stray::testing::write_text(s.file, "not a checkpoint at all");
  try {
    begin_checkpoints(settings);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a stray checkpoint"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stray
