// The error convention of the hpn tool, walked over every subcommand: one bad value per
// validated option gives exit code 2 and a one-line message naming the flag as typed.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_util.h"
#include "test_util.h"

namespace hpn {
namespace {

using testing::CountLines;
using testing::Result;
using testing::RunHpn;

struct BadValue {
  std::string command_line;  // the subcommand with one bad flag
  std::string flag;          // the flag its message must name
};

class CliErrors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    const std::string d = Path("d.h5");
    ASSERT_EQ(RunHpn("generate --seed 1 --operators 3 --tasks 2 --episodes 2 --steps 30 -q --out " + d).exit_code, 0);
    ASSERT_EQ(RunHpn("train dynamics --data " + d + " --hidden 8 --epochs 2 -q --out " + Path("f.json")).exit_code, 0);
    ASSERT_EQ(RunHpn("train habit --data " + d + " --hidden 8 --epochs 2 -q --out " + Path("g.json")).exit_code, 0);
    ASSERT_EQ(RunHpn("train habit --pooled --data " + d + " --hidden 8 --epochs 2 -q --out " + Path("p.json")).exit_code,
              0);
    ASSERT_EQ(RunHpn("flow train --target moons --iterations 5 -q --out " + Path("toy.json")).exit_code, 0);
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Path(const std::string& name) { return (*dir_ / name).string(); }

  static testing::TempDir* dir_;
};
testing::TempDir* CliErrors::dir_ = nullptr;

TEST_F(CliErrors, EveryValidatedOptionOfEverySubcommandExitsTwoNamingItsFlag) {
  const std::string d = " --data " + Path("d.h5"), f = " --dynamics " + Path("f.json"), g = " --habits " + Path("g.json");
  const std::string p = Path("p.json"), out = " --out " + Path("r.json"), dir = dir_->path().string();
  const std::string score = "score" + d + f + g + out, adapt = "adapt" + d + f + " --regime freeze --shots 5 --operator 1" + out;
  const std::string train = "train dynamics" + d + out, habit = "train habit" + d + out;
  const std::string toy = "flow toy --iterations 5 --samples 20 --seed 0" + out;
  const std::vector<BadValue> cases = {
      {"generate --out " + Path("x.h5") + " --world mars", "--world"},
      {"generate --out " + Path("x.h5") + " --seed -1", "--seed"},
      {"generate --out " + Path("x.h5") + " --operators 0", "--operators"},
      {"generate --out " + Path("x.h5") + " --tasks 0", "--tasks"},
      {"generate --out " + Path("x.h5") + " --episodes 0", "--episodes"},
      {"generate --out " + Path("x.h5") + " --steps 0", "--steps"},
      {"generate --out " + Path("x.h5") + " --waypoints 0", "--waypoints"},
      {"generate --out " + Path("x.h5") + " --command exact", "--command"},
      {"generate --out " + Path("x.txt"), "--out"},
      {"generate --out " + dir, "--out"},
      {"info " + p, "--file"},
      {train + " --model lstm", "--model"},
      {train + " --hidden 0", "--hidden"},
      {train + " --activation gelu", "--activation"},
      {train + " --hinge -1", "--hinge"},
      {train + " --exclude-operator 9", "--exclude-operator"},
      {train + " --seed -1", "--seed"},
      {train + " --epochs 0", "--epochs"},
      {train + " --batch-size 0", "--batch-size"},
      {train + " --lr -1", "--lr"},
      {train + " --validation 0.95", "--validation"},
      {train + " --patience 0", "--patience"},
      {train + " --precision float16", "--precision"},
      {train + " --threads 0", "--threads"},
      {habit + " --density mixture --precision float32", "--precision"},
      {"demo --quick --precision half --out-dir " + dir, "--precision"},
      {"train dynamics --data " + p + out, "--data"},
      {habit + " --hidden x", "--hidden"},
      {habit + " --activation gelu", "--activation"},
      {habit + " --epochs 0", "--epochs"},
      {habit + " --density gamma", "--density"},
      {habit + " --density mixture --components 0", "--components"},
      {habit + " --density mixture --min-sigma 0", "--min-sigma"},
      {habit + " --density flow --flow-iterations 0", "--flow-iterations"},
      {habit + " --density flow --flow-tolerance 0", "--flow-tolerance"},
      {habit + " --density flow --flow-sigma -1", "--flow-sigma"},
      {habit + " --components 2", "--components"},  // a gaussian has none
      {habit + " --density mixture --flow-iterations 10", "--flow-iterations"},
      {"train state-prior" + d + out + " --components 0", "--components"},
      {"train state-prior" + d + out + " --iterations 0", "--iterations"},
      {adapt + " --regime frozen", "--regime"},
      {adapt + " --shots 0", "--shots"},
      {adapt + " --shots 100000", "--shots"},
      {adapt + " --operator 9", "--operator"},
      {adapt + " --command exact", "--command"},
      {adapt + " --corrupt ax3", "--corrupt"},
      {adapt + " --interface-hidden x", "--interface-hidden"},
      {adapt + " --action-weight -1", "--action-weight"},
      {adapt + " --lr 0", "--lr"},
      {"adapt" + d + " --dynamics " + Path("g.json") + " --regime freeze --shots 5 --operator 1" + out, "--dynamics"},
      {score + " --candidates 1", "--candidates"},
      {score + " --generators dataset,psychic", "--generators"},
      {score + " --trials 0", "--trials"},
      {score + " --lambda -1", "--lambda"},
      {score + " --chunk 0", "--chunk"},
      {score + " --precision float16", "--precision"},
      {score + " --threads -2", "--threads"},
      {score + " --physics magic", "--physics"},
      {score + " --physics flow", "--flow"},
      {score + " --seeds 0,0", "--seeds"},
      {score + " --seeds 0,-1", "--seeds"},
      {score + " --seed 3 --seeds 1,2", "--seed"},
      {score + " --pooled-habits " + Path("g.json"), "--pooled-habits"},
      {"score" + d + f + " --habits " + p + out, "--habits"},
      {"score" + d + " --dynamics " + Path("d.h5") + g + out, "--dynamics"},
      {"past" + d + f + g + " --map --trials 0" + out, "--trials"},
      {"past" + d + f + g + " --map --prior-sigma 0" + out, "--prior-sigma"},
      {"past" + d + f + g + out, "--map"},
      {"assign" + d + g + " --tau 0" + out, "--tau"},
      {"assign" + d + " --habits " + p + out, "--habits"},
      {"intervene" + d + f + " --mix 0" + out, "--mix"},
      {"intervene" + d + f + " --seeds a" + out, "--seeds"},
      {"multistep" + d + f + " --horizons 0" + out, "--horizons"},
      {"multistep" + d + f + " --windows 0" + out, "--windows"},
      {"louo" + d + " --epochs 0" + out, "--epochs"},
      {"louo" + d + " --operators 7" + out, "--operators"},
      {"louo" + d + " --hidden x" + out, "--hidden"},
      {"fingerprint" + d + g + out, "--habits"},
      {"fingerprint" + d + " --habits " + p + " --seeds 1,1" + out, "--seeds"},
      {toy + " --source moons", "--source"},
      {toy + " --target circles", "--target"},
      {toy + " --width 0", "--width"},
      {toy + " --method ddpm", "--method"},
      {toy + " --pairing greedy", "--pairing"},
      {toy + " --iterations 0", "--iterations"},
      {toy + " --batch 0", "--batch"},
      {toy + " --lr 0", "--lr"},
      {toy + " --sigma -1", "--sigma"},
      {toy + " --samples 0", "--samples"},
      {toy + " --rtol 0", "--rtol"},
      {toy + " --atol 0", "--atol"},
      {"flow toy --seed -1" + out, "--seed"},
      {"flow train --target circles" + out, "--target"},
      {"flow train" + d + " --conditioning psychic" + out, "--conditioning"},
      {"flow train --target moons --checkpoint-every -1" + out, "--checkpoint-every"},
      {"flow train --target moons --hidden x" + out, "--hidden"},
      {"flow sample --model " + Path("toy.json") + " --method rk4" + out, "--method"},
      {"flow sample --model " + Path("toy.json") + " --rtol 0" + out, "--rtol"},
      {"flow sample --model " + Path("toy.json") + " --count 0" + out, "--count"},
      {"flow sample --model " + Path("toy.json") + d + out, "--data"},
      {"flow sample --model " + Path("d.h5") + out, "--model"},
      {"flow logp --model " + Path("toy.json") + " --trace fast" + out, "--trace"},
      {"flow logp --model " + Path("toy.json") + " --method rk4" + out, "--method"},
      {"flow physics" + d + " --test-fraction 1.5" + out, "--test-fraction"},
      {"flow physics" + d + " --iterations 0" + out, "--iterations"},
      {"flow adapt" + d + " --operator 9" + out, "--operator"},
      {"flow adapt" + d + " --shots x" + out, "--shots"},
      {"flow adapt" + d + " --shots 100000 --iterations 2 --heldout 5" + out, "--shots"},
      {"flow adapt" + d + " --interface-iterations 0" + out, "--interface-iterations"},
      {"flow adapt" + d + " --scratch-iterations 0" + out, "--scratch-iterations"},
      {"flow adapt" + d + " --heldout 0" + out, "--heldout"},
      {"demo --epochs 0 --out-dir " + Path("demo"), "--epochs"},
      {"demo --trials 0 --out-dir " + Path("demo"), "--trials"},
      {"demo --seed -5 --out-dir " + Path("demo"), "--seed"},
      {"score --dyn x", "--dyn"},  // no prefix guessing
  };
  for (const BadValue& c : cases) {
    const Result r = RunHpn(c.command_line);
    EXPECT_EQ(r.exit_code, 2) << c.command_line << "\n" << r.out;
    EXPECT_NE(r.out.find(c.flag), std::string::npos) << c.command_line << "\n" << r.out;
    EXPECT_EQ(CountLines(r.out), 1u) << c.command_line << "\n" << r.out;
    EXPECT_EQ(r.out.find("::"), std::string::npos) << "a function name in: " << r.out;
  }
}

// A failure with well-formed inputs is exit 1: here, a file that is not there.
TEST_F(CliErrors, AnUnreadableFileExitsOne) {
  const Result r = RunHpn("info " + Path("missing.h5"));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(CountLines(r.out), 1u) << r.out;
}

// A file that crashes, hangs or exhausts libhdf5 (fuzz/known_library_crashes/) is a
// failure like any corrupted file: exit 1 and one line, through the whole-file reader
// (info) and the episode stream (train dynamics), never a signal.
TEST_F(CliErrors, AFileThatCrashesLibhdf5ExitsOneWithOneLine) {
  const std::filesystem::path crashes =
      std::filesystem::path(HPN_SOURCE_DIR) / "fuzz" / "known_library_crashes" / "hdf5_dataset_fuzzer";
  int inputs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(crashes)) {
    const std::string file = Path(entry.path().filename().string() + ".h5");
    std::filesystem::copy_file(entry.path(), file, std::filesystem::copy_options::overwrite_existing);
    for (const std::string& command :
         {"info " + file, "train dynamics --data " + file + " --hidden 8 --epochs 1 -q --out " + Path("never.json")}) {
      const Result r = testing::RunCommand("HPN_HDF5_CHECK_SECONDS=2 " + std::string(HPN_TOOL_PATH) + " " + command);
      EXPECT_EQ(r.exit_code, 1) << command << "\n" << r.out;
      EXPECT_EQ(CountLines(r.out), 1u) << command << "\n" << r.out;
      EXPECT_NE(r.out.find(file), std::string::npos) << r.out;
    }
    ++inputs;
  }
  EXPECT_EQ(inputs, 12);
  EXPECT_FALSE(std::filesystem::exists(Path("never.json")));
}

TEST_F(CliErrors, HelpPrintsDefaultsAsTyped) {
  const Result r = RunHpn("train dynamics --help");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("(=0.1)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("0.10000000000000001"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace hpn
