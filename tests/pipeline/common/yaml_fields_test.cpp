#include "halfdr/common/yaml_fields.h"
#include "halfdr/geometry/pose_yaml.h"

#include "halfdr/geometry/pose.h"
#include "test_support.h"

namespace halfdr::yaml {
namespace {

TEST(YamlFieldsTest, ReadsTypedFieldsAndReportsEveryProblem) {
  const YAML::Node node = YAML::Load("a: 1.5\nb: seven\nc: [1, 2, x]\nd: true\nextra: 1\n");
  ProblemList problems;
  MapReader reader(node, "f.yaml", "thing", &problems);
  EXPECT_DOUBLE_EQ(reader.Number("a"), 1.5);
  EXPECT_EQ(reader.Integer("b", 3, 0, 10), 0);
  EXPECT_EQ(reader.Numbers("c", 3).size(), 3u);
  EXPECT_TRUE(reader.Boolean("d", false));
  EXPECT_DOUBLE_EQ(reader.Number("absent", 2.5), 2.5);
  EXPECT_EQ(reader.String("name"), "");
  reader.RejectUnknownKeys();
  const std::vector<std::string>& p = problems.problems();
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0], "f.yaml:2: thing: b (\"seven\") should be a whole number in [0, 10]");
  EXPECT_EQ(p[1], "f.yaml:3: thing: c[2] (\"x\") should be a finite number");
  EXPECT_EQ(p[2], "f.yaml:1: thing: missing \"name\" (a string)");
  EXPECT_EQ(p[3], "f.yaml:5: thing: unknown key \"extra\"; expected one of: a, absent, b, c, d, name");
}

TEST(YamlFieldsTest, PoseRoundTrip) {
  const Eigen::Isometry3d X = PoseFromXyzRpy({0.1, -0.2, 0.3}, {0.4, -0.5, 2.9});
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  EmitPose(out, X);
  ProblemList problems;
  MapReader reader(YAML::Load(out.c_str()), "pose", "", &problems);
  EXPECT_TRUE(ReadPose(reader).isApprox(X, 1e-14));
  EXPECT_TRUE(problems.empty());
}

TEST(YamlFieldsTest, NotAMapping) {
  ProblemList problems;
  MapReader reader(YAML::Load("[1, 2]"), "f.yaml", "rig", &problems);
  EXPECT_FALSE(reader.valid());
  ASSERT_EQ(problems.problems().size(), 1u);
  EXPECT_EQ(problems.problems()[0], "f.yaml:1: rig: expected a mapping of keys to values, found <a sequence>");
}

// An alias is the node its anchor names: one inside that node made a cycle, on which the
// duplicate-key check recursed until the stack overflowed (seen while writing tests/fuzz:
// `halfdr rig check` crashed on "rig: &a [*a]").
TEST(YamlFieldsTest, AnAliasInsideItsOwnNodeIsAnError) {
  const testing::ScratchDir dir;
  EXPECT_EQ(testing::InputErrorOf([&] { LoadFile(dir.Write("seq.yaml", "rig: &a [*a]\n")); }),
            (dir.path() / "seq.yaml").string() +
                ":1: this sequence contains an alias of itself (a cycle); an alias may only repeat a node outside it");
  EXPECT_EQ(testing::InputErrorOf([&] { LoadFile(dir.Write("map.yaml", "rig:\n  a: &a\n    b: [1, *a]\n")); }),
            (dir.path() / "map.yaml").string() +
                ":2: this mapping contains an alias of itself (a cycle); an alias may only repeat a node outside it");
}

// Aliases of aliases repeat a node exponentially often; each node is checked once.
TEST(YamlFieldsTest, NestedAliasesLoadWithoutWalkingEveryRepeat) {
  const testing::ScratchDir dir;
  std::string text = "l0: &l0 [{a: 1}, {a: 1}]\n";
  // (Built with append: GCC 12 warns falsely about operator+ on a short string, its bug
  // 105651.)
  for (int level = 1; level <= 60; ++level) {
    const std::string name = std::to_string(level);
    const std::string previous = std::to_string(level - 1);
    text.append("l").append(name).append(": &l").append(name);
    text.append(" [*l").append(previous).append(", *l").append(previous).append("]\n");
  }
  EXPECT_TRUE(LoadFile(dir.Write("laughs.yaml", text)).IsMap());
  // A key given twice under a repeated node is still found, once.
  EXPECT_EQ(testing::InputErrorOf([&] { LoadFile(dir.Write("dup.yaml", "a: &a {k: 1, k: 2}\nb: [*a, *a]\n")); }),
            (dir.path() / "dup.yaml").string() +
                ":1: duplicate key \"k\" (first at line 1); a key may appear once in a mapping");
}

// yaml-cpp read bytes that are not UTF-8 as they were and wrote them back as U+FFFD: a
// dataset's image name "center\x7f\xc0arm" changed when the dataset was written again
// (found by tests/fuzz).
TEST(YamlFieldsTest, TextThatIsNotUtf8IsAnError) {
  const testing::ScratchDir dir;
  EXPECT_EQ(testing::InputErrorOf([&] { LoadFile(dir.Write("bad.yaml", "a: 1\nimages: [center_\xc0" "arm]\n")); }),
            (dir.path() / "bad.yaml").string() + ":2:17: not UTF-8 text (byte 0xc0); expected a YAML file in UTF-8");
  EXPECT_EQ(testing::InputErrorOf([&] { LoadFile(dir.Write("cut.yaml", "name: caf\xc3")); }),
            (dir.path() / "cut.yaml").string() + ":1:10: not UTF-8 text (byte 0xc3); expected a YAML file in UTF-8");
  EXPECT_EQ(testing::InputErrorOf([&] { LoadFile(dir.Write("surrogate.yaml", "name: \xed\xa0\x80\n")); }),
            (dir.path() / "surrogate.yaml").string() + ":1:7: not UTF-8 text (byte 0xed); expected a YAML file in UTF-8");
  EXPECT_EQ(LoadFile(dir.Write("good.yaml", "\xef\xbb\xbfname: caf\xc3\xa9 \xf0\x9f\xa4\x96\n"))["name"].as<std::string>(),
            "caf\xc3\xa9 \xf0\x9f\xa4\x96");
}

// yaml-cpp read a NUL into an image name and wrote it back as bytes that are not UTF-8
// (found by fuzz_dataset in a 10-minute run); YAML allows no control characters but tab,
// line feed and carriage return.
TEST(YamlFieldsTest, ControlCharactersAreAnError) {
  const testing::ScratchDir dir;
  EXPECT_EQ(testing::InputErrorOf([&] { LoadFile(dir.Write("nul.yaml", std::string("images: [center") + '\0' + "_color]\n")); }),
            (dir.path() / "nul.yaml").string() + ":1:16: a control character (byte 0x00); YAML allows only tab, line feed and "
                                                 "carriage return");
  EXPECT_EQ(testing::InputErrorOf([&] { LoadFile(dir.Write("del.yaml", "a: 1\nname: x\x7fy\n")); }),
            (dir.path() / "del.yaml").string() + ":2:8: a control character (byte 0x7f); YAML allows only tab, line feed and "
                                                 "carriage return");
  EXPECT_EQ(LoadFile(dir.Write("tabs.yaml", "a: 1\r\nb: \"x\ty\"\n"))["b"].as<std::string>(), "x\ty");
}

}  // namespace
}  // namespace halfdr::yaml
