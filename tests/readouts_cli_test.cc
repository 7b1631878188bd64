// hpn intervene | multistep | louo | fingerprint, run as a user would.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "test_util.h"

namespace hpn {
namespace {

using testing::CountLines;
using testing::Result;
using testing::RunHpn;

TEST(ReadoutsCli, EveryReadoutWritesItsStableKeys) {
  testing::TempDir dir;
  const std::string data = (dir / "d.h5").string(), f = (dir / "f.json").string(), g = (dir / "g.json").string();
  ASSERT_EQ(RunHpn("generate --world arm7 --seed 2 --operators 3 --tasks 2 --episodes 3 --steps 30 --out " + data)
                .exit_code, 0);
  ASSERT_EQ(RunHpn("train dynamics --data " + data + " --model residual --hidden 32 --epochs 10 --seed 0 -q --out " + f)
                .exit_code, 0);
  ASSERT_EQ(RunHpn("train habit --data " + data + " --pooled --hidden 16 --epochs 10 --seed 0 -q --out " + g).exit_code,
            0);

  const std::string intervene = (dir / "i.json").string(), items = (dir / "items.csv").string();
  const Result i = RunHpn("intervene --data " + data + " --dynamics " + f + " --items-csv " + items + " --out " + intervene);
  ASSERT_EQ(i.exit_code, 0) << i.out;
  const nlohmann::json ij = testing::ReadJsonFile(intervene);
  for (const char* key : {"shuffle", "mix", "swap_user", "zero"}) {
    EXPECT_TRUE(ij["ratios"][key].is_number()) << key;
    EXPECT_TRUE(ij["std"]["ratios"][key].is_number()) << key;
  }
  EXPECT_EQ(ij["seeds"].size(), 3u);
  EXPECT_GT(CountLines(testing::ReadBytes(items)), 4u);

  const std::string multistep = (dir / "m.json").string();
  ASSERT_EQ(RunHpn("multistep --data " + data + " --dynamics " + f + " --seeds 0 -q --out " + multistep).exit_code, 0);
  for (const char* h : {"1", "5", "10"}) EXPECT_TRUE(testing::ReadJsonFile(multistep)["ratios"][h].is_number()) << h;

  const std::string fingerprint = (dir / "fp.json").string();
  ASSERT_EQ(RunHpn("fingerprint --data " + data + " --habits " + g + " -q --out " + fingerprint).exit_code, 0);
  for (const char* key : {"accuracy", "majority", "scramble"}) {
    EXPECT_TRUE(testing::ReadJsonFile(fingerprint)[key].is_number()) << key;
  }

  const std::string louo = (dir / "l.json").string();
  ASSERT_EQ(RunHpn("louo --data " + data + " --hidden 16 --epochs 3 --operators 0,1 -q --out " + louo).exit_code, 0);
  const nlohmann::json lj = testing::ReadJsonFile(louo);
  EXPECT_TRUE(lj["ratios"]["pooled_others"].is_number());
  EXPECT_TRUE(lj["ratios"]["single_other"].is_number());
  EXPECT_EQ(lj["operators"].size(), 2u);

  // Bad input: one line, non-zero, nothing written.
  for (const std::string& arguments :
       {"louo --data " + data + " --operators 7 --out " + (dir / "x.json").string(),
        "fingerprint --data " + data + " --habits " + f + " --out " + (dir / "x.json").string(),
        "multistep --data " + data + " --dynamics " + f + " --horizons 0 --out " + (dir / "x.json").string()}) {
    const Result r = RunHpn(arguments);
    EXPECT_NE(r.exit_code, 0) << arguments;
    EXPECT_EQ(CountLines(r.out), 1u) << arguments << ": " << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
}

}  // namespace
}  // namespace hpn
