// A typed record's JSON from its field table (hpn/internal/json_fields.h), and typed runs
// over seeds read back from the records other ranks sent (hpn/studies/seeded_runs.h).
#include "hpn/internal/json_fields.h"

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hpn/job_ranks.h"
#include "hpn/studies/seeded_runs.h"

namespace hpn {
namespace {

using internal::FieldsFromJson;
using internal::FieldsToJson;
using internal::JsonField;

struct Leaf {
  double value = 0.0;
  std::string name;
  static constexpr auto Fields() {
    return std::tuple{JsonField{"value", &Leaf::value}, JsonField{"name", &Leaf::name}};
  }
};

struct Tagged : Leaf {
  int tag = 0;
  static constexpr auto Fields() { return std::tuple_cat(Leaf::Fields(), std::tuple{JsonField{"tag", &Tagged::tag}}); }
};

struct Record {
  Leaf leaf;
  double ratio = 0.0;
  std::map<std::string, std::map<std::string, Tagged>> cells;
  std::vector<Leaf> list;
  std::vector<double> values;
  static constexpr auto Fields() {
    return std::tuple{JsonField{"nested/leaf", &Record::leaf}, JsonField{"ratio", &Record::ratio},
                      JsonField{"cells", &Record::cells}, JsonField{"list", &Record::list},
                      JsonField{"values", &Record::values}};
  }
};

Record Example() {
  Record r;
  r.leaf = {1.5, "a"};
  r.ratio = std::nan("");
  r.cells["clean"]["freeze"] = {};
  r.cells["clean"]["freeze"].value = 0.25;
  r.cells["clean"]["freeze"].tag = 3;
  r.list = {{2.0, "b"}, {3.0, "c"}};
  r.values = {0.1, 0.2};
  return r;
}

TEST(JsonFields, WritesTheLayoutItsTableNames) {
  const nlohmann::json j = nlohmann::json::parse(FieldsToJson(Example()).dump());
  EXPECT_EQ(j["nested"]["leaf"]["name"], "a");
  EXPECT_TRUE(j["ratio"].is_null());  // NaN, as nlohmann dumps it (the report writer refuses it)
  EXPECT_EQ(j["cells"]["clean"]["freeze"]["tag"], 3);
  EXPECT_EQ(j["cells"]["clean"]["freeze"]["value"], 0.25);
  EXPECT_EQ(j["list"][1]["name"], "c");
  EXPECT_EQ(j["values"], nlohmann::json({0.1, 0.2}));
}

TEST(JsonFields, ReadsBackWhatItWrote) {
  const Record back = FieldsFromJson<Record>(nlohmann::json::parse(FieldsToJson(Example()).dump()));
  EXPECT_EQ(back.leaf.value, 1.5);
  EXPECT_TRUE(std::isnan(back.ratio));
  EXPECT_EQ(back.cells.at("clean").at("freeze").tag, 3);
  EXPECT_EQ(back.cells.at("clean").at("freeze").value, 0.25);
  ASSERT_EQ(back.list.size(), 2u);
  EXPECT_EQ(back.list[1].name, "c");
  EXPECT_EQ(back.values, std::vector<double>({0.1, 0.2}));
  EXPECT_EQ(FieldsToJson(back).dump(), FieldsToJson(Example()).dump());
}

// HPN_JSON_FIELDS names each member once: its key is the member's name, for one member
// or many.
struct Named {
  int count = 0;
  double share = 0.0;
  std::vector<int> ids;
  HPN_JSON_FIELDS(Named, count, share, ids)
};
struct Single {
  std::string label;
  HPN_JSON_FIELDS(Single, label)
};

TEST(JsonFields, TheMacroKeysEachMemberByItsName) {
  EXPECT_EQ(FieldsToJson(Named{3, 0.25, {1, 2}}), (nlohmann::json{{"count", 3}, {"share", 0.25}, {"ids", {1, 2}}}));
  EXPECT_EQ(std::tuple_size_v<decltype(Named::Fields())>, 3u);
  EXPECT_EQ(FieldsFromJson<Single>(nlohmann::json{{"label", "x"}}).label, "x");
  const Named back = FieldsFromJson<Named>(FieldsToJson(Named{7, 0.5, {4}}));
  EXPECT_EQ(back.count, 7);
  EXPECT_EQ(back.ids, std::vector<int>{4});
}

TEST(JsonFields, RefusesAMissingKeyOrAnotherType) {
  nlohmann::json j = FieldsToJson(Example());
  j["nested"]["leaf"].erase("name");
  EXPECT_THROW(FieldsFromJson<Record>(j), nlohmann::json::out_of_range);
  j = FieldsToJson(Example());
  j["nested"]["leaf"]["name"] = 7;
  EXPECT_THROW(FieldsFromJson<Record>(j), nlohmann::json::type_error);
}

struct Partial {
  std::optional<double> share;                                  // null when undefined
  std::optional<std::map<std::string, Leaf>> extras;            // absent when not run
  static constexpr auto Fields() {
    return std::tuple{JsonField{"share", &Partial::share},
                      JsonField{"extras", &Partial::extras, internal::WhenEmpty::kOmitted}};
  }
};

TEST(JsonFields, WritesAnEmptyOptionalAsNullOrNotAtAll) {
  const nlohmann::json empty = FieldsToJson(Partial{});
  EXPECT_TRUE(empty.contains("share"));
  EXPECT_TRUE(empty["share"].is_null());
  EXPECT_FALSE(empty.contains("extras"));
  const Partial none = FieldsFromJson<Partial>(empty);
  EXPECT_FALSE(none.share.has_value());
  EXPECT_FALSE(none.extras.has_value());
  Partial full;
  full.share = 0.25;
  full.extras = std::map<std::string, Leaf>{{"a", {1.0, "x"}}};
  const Partial back = FieldsFromJson<Partial>(nlohmann::json::parse(FieldsToJson(full).dump()));
  EXPECT_EQ(back.share, 0.25);
  ASSERT_TRUE(back.extras.has_value());
  EXPECT_EQ(back.extras->at("a").name, "x");
  // A null-when-empty figure must be there: its absence is a layout this table did not write.
  EXPECT_THROW(FieldsFromJson<Partial>(nlohmann::json::object()), nlohmann::json::out_of_range);
}

// Rank 0 of 2 without MPI: the other rank's records are what it would have sent.
class FirstOfTwo final : public JobRanks {
 public:
  explicit FirstOfTwo(std::string other) : other_(std::move(other)) {}
  int rank() const override { return 0; }
  int size() const override { return 2; }
  std::vector<std::string> AllGather(const std::string& mine) const override { return {mine, other_}; }
  void SumInPlace(std::span<double>) const override {}
  void SumInPlace(std::span<float>) const override {}
  void Broadcast(std::string*) const override {}

 private:
  std::string other_;
};

TEST(SeededRuns, TypedRunsOfOtherRanksAreReadFromTheirRecords) {
  const auto run = [](uint64_t seed) {
    Leaf l;
    l.value = 0.5 * static_cast<double>(seed);
    l.name = "seed " + std::to_string(seed);
    return l;
  };
  const std::vector<uint64_t> seeds = {4, 7, 9};
  // Rank 1 runs the seed at position 1 (7) and sends its record, stamped with its seed.
  nlohmann::json sent = nlohmann::json::array({FieldsToJson(run(7))});
  sent[0]["seed"] = 7;
  const std::vector<uint8_t> cbor = nlohmann::json::to_cbor(sent);
  const FirstOfTwo ranks(std::string(cbor.begin(), cbor.end()));
  int calls = 0;
  const studies::SeededRuns<Leaf> spread = studies::RepeatOverSeeds<Leaf>(
      seeds, studies::SeedScope::kDraws, &ranks, [&](uint64_t seed) { ++calls; return run(seed); });
  EXPECT_EQ(calls, 2);  // seeds 4 and 9 here; 7 on the other rank
  const studies::SeededRuns<Leaf> alone =
      studies::RepeatOverSeeds<Leaf>(seeds, studies::SeedScope::kDraws, nullptr, run);
  ASSERT_EQ(spread.runs.size(), 3u);
  EXPECT_EQ(spread.runs[1].name, "seed 7");
  EXPECT_EQ(spread.report.dump(), alone.report.dump());
  EXPECT_EQ(spread.Mean(&Leaf::value), alone.Mean(&Leaf::value));
  EXPECT_DOUBLE_EQ(alone.Mean(&Leaf::value), 0.5 * (4 + 7 + 9) / 3.0);
  EXPECT_EQ(alone.report["value"].get<double>(), alone.Mean(&Leaf::value));
}

}  // namespace
}  // namespace hpn
