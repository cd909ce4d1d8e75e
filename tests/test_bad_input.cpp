// Bad input: one message naming what is wrong, exit status 2, nothing written (SPEC.md §5).
#include <catch2/catch.hpp>
#include <filesystem>

#include "test_support.hpp"

using namespace shearcell;

namespace {

struct BadCase {
  const char* what;
  const char* config;     // TOML text
  const char* must_name;  // the message must contain this
};

const BadCase kCases[] = {
    {"unknown key", "[contact]\nkn = 352.1\n", "contact.kn"},
    {"unknown section", "[contakt]\nk_n = 352.1\n", "contakt.k_n"},
    {"wrong type", "[contact]\nk_n = \"stiff\"\n", "contact.k_n"},
    {"zero physical constant", "[contact]\nk_n = 0.0\n", "contact.k_n"},
    {"negative mass", "[disks]\nsmall_mass = -1e-4\n", "disks.small_mass"},
    {"negative count", "[disks]\nn_large = -3\n", "disks.n_large"},
    {"more disks than fit the ring", "[disks]\nn_small = 9000\n", "more disks than fit"},
    {"more disks than fit the expanded ring",
     "[disks]\nn_small = 2600\nn_large = 420\n[walls]\nprepare_radius = 0.26\n", "could not place"},
    {"dt above the stability limit", "[time]\ndt = 2e-3\n", "stability limit"},
    {"approach radius outside the ring's travel",
     "[compress]\napproach_radius = 0.2\napproach_duration = 0.5\n", "compress.approach_radius"},
    {"approach radius without a duration", "[compress]\napproach_radius = 0.3\n",
     "compress.approach_duration"},
    {"key of the other scene",
     "scene = \"particles\"\n[particles]\nfile = \"x.csv\"\n[walls]\nring_radius = 0.3\n",
     "walls.ring_radius"},
    {"unreadable particle file", "scene = \"particles\"\n[particles]\nfile = \"missing.csv\"\n",
     "missing.csv"},
    {"unknown scene", "scene = \"hopper\"\n", "scene"},
    {"TOML syntax", "[contact\nk_n = 1\n", "TOML"},
};

}  // namespace

TEST_CASE("bad input exits with status 2, names the problem and writes nothing", "[input]") {
  for (const BadCase& bad : kCases) {
    SECTION(bad.what) {
      test::TempDir dir;
      const std::string cfg = dir / "bad.toml";
      test::write_text(cfg, bad.config);
      for (const char* cmd : {"check", "run"}) {
        std::vector<std::string> args = {cmd, cfg};
        if (std::string(cmd) == "run") args.insert(args.end(), {"--out", dir / "out"});
        const auto r = test::run_cli(args);
        INFO(cmd << ": " << r.err);
        CHECK(r.status == 2);
        CHECK(r.err.find(bad.must_name) != std::string::npos);
        CHECK(r.out.empty());
        CHECK_FALSE(std::filesystem::exists(dir / "out"));
      }
    }
  }
}

TEST_CASE("a missing config, an existing run directory and bad options exit with status 2",
          "[input]") {
  test::TempDir dir;
  const std::string good = test::source_path("configs/quickstart.toml");
  SECTION("missing config file") {
    const auto r = test::run_cli({"run", dir / "nope.toml", "--out", dir / "out"});
    CHECK(r.status == 2);
    CHECK(r.err.find("nope.toml") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "out"));
  }
  SECTION("non-empty --out is never overwritten") {
    std::filesystem::create_directories(dir / "out");
    test::write_text(dir / "out/precious.txt", "keep me");
    const auto r = test::run_cli({"run", good, "--out", dir / "out", "--until", "0.01"});
    CHECK(r.status == 2);
    CHECK(r.err.find("not empty") != std::string::npos);
    CHECK(std::filesystem::directory_iterator(dir / "out")->path().filename() == "precious.txt");
    CHECK(test::read_text(dir / "out/precious.txt") == "keep me");
  }
  SECTION("unknown --set key") {
    const auto r = test::run_cli({"run", good, "--out", dir / "out", "--set", "shear.omgea=0.2"});
    CHECK(r.status == 2);
    CHECK(r.err.find("shear.omgea") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "out"));
  }
  SECTION("unknown option and missing subcommand") {
    CHECK(test::run_cli({"run", good, "--out", dir / "out", "--frobnicate"}).status == 2);
    CHECK(test::run_cli({}).status == 2);
    CHECK_FALSE(std::filesystem::exists(dir / "out"));
  }
}

TEST_CASE("a particle file with a bad row is refused with its line number", "[input]") {
  test::TempDir dir;
  test::write_text(dir / "disks.csv",
                   "id,x,y,vx,vy,spin,diameter,mass,fixed\n0,0,0,0,0,0,7.42e-3,2.75e-4,0\n1,0.01,0,"
                   "0,0,0,abc,2.75e-4,0\n");
  test::write_text(dir / "p.toml", "scene = \"particles\"\n[particles]\nfile = \"disks.csv\"\n");
  const auto r = test::run_cli({"check", dir / "p.toml"});
  CHECK(r.status == 2);
  CHECK(r.err.find("disks.csv:3") != std::string::npos);
  CHECK(r.err.find("diameter") != std::string::npos);
}

TEST_CASE("the resolved config reads back as the same config", "[input]") {
  test::TempDir dir;
  const auto r = test::run_cli({"run", test::source_path("configs/quickstart.toml"), "--out",
                                dir / "run", "--until", "0.01"});
  REQUIRE(r.status == 0);
  const auto again = test::run_cli({"check", dir / "run/config.toml"});
  REQUIRE(again.status == 0);
  const auto orig = test::run_cli(
      {"check", test::source_path("configs/quickstart.toml"), "--set", "shear.until=0.01"});
  for (const char* key : {"packing_fraction", "dt_s", "n_wall_outer", "phases"})
    CHECK(test::output_value(again.out, key) == test::output_value(orig.out, key));
}
