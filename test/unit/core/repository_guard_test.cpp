// SPDX-License-Identifier: MIT
// The repository stands on its own (issue 18): no tracked file may depend on a path outside
// the checkout (a sibling folder reached with "..", an absolute path of one machine such as
// a home or work directory), and every cited Markdown document, with the section number it
// cites, must exist in the repository. Scratch paths under /tmp are fine: programs create
// them at run time. The scanner below runs on the real tree and, in the self-tests, on a
// small planted tree, so the check itself is shown to fail on bad lines.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

/// One offending line: file relative to the scanned root, 1-based line number, why.
struct Finding {
  enum class Kind { kOutsidePath, kCitation };
  Kind kind = Kind::kCitation;
  std::string file;
  int line = 0;
  std::string reason;
  std::string text;
};

std::vector<Finding> ofKind(const std::vector<Finding>& all, Finding::Kind kind) {
  std::vector<Finding> out;
  for (const auto& f : all)
    if (f.kind == kind) out.push_back(f);
  return out;
}

std::string describe(const std::vector<Finding>& findings) {
  std::ostringstream s;
  for (const auto& f : findings) s << f.file << ":" << f.line << ": " << f.reason << ": " << f.text << "\n";
  return s.str();
}

/// Paths that reach outside the checkout. Built from pieces so that this file itself does
/// not contain the forbidden text.
const std::regex& outsidePathPattern() {
  const std::string up = R"(\.\./+)";
  static const std::regex r(
      up + "shared\\b"                                                         // the sibling folder
      "|(^|[^A-Za-z0-9_./-])shared/(data|docs|seeds|bench|hooks)\\b"           // ... named without ..
      "|(^|[^A-Za-z0-9_.~-])/(work|root|mnt)/"                                 // machine directories
      "|(^|[^A-Za-z0-9_.~-])/(home|Users)/[A-Za-z0-9_.-]+");                   // a user's home
  return r;
}

/// A Markdown file name in a comment or document: letters, digits, _ . - and / before ".md".
const std::regex& markdownPattern() {
  static const std::regex r(R"(([A-Za-z0-9_./-]*[A-Za-z0-9_-])\.md\b)");
  return r;
}

/// Section numbers right after a citation, also after a closing quote or an opening
/// parenthesis: "§1.5, §1.6", "§3 and §6", "1.1", "` §2", "(§5 the method". The two-byte "§"
/// sits in a group so that "?" applies to all of it.
const std::regex& sectionListPattern() {
  static const std::regex r(
      R"(^[`'"*]*\s*\(?\s*((?:§)\s*\d+(\.\d+)*(\s*(,|and|&)\s*(?:§)?\s*\d+(\.\d+)*)*|\d+(\.\d+)*\b))");
  return r;
}

/// Numbered headings of a Markdown file ("## 1. Contact physics", "### 1.6 Clumps",
/// "## §5 ..."): every number and each of its prefixes ("1.6" also gives "1").
std::set<std::string> headingNumbers(const fs::path& md) {
  static const std::regex h(R"(^#{1,6}\s+(?:§)?\s*(\d+(\.\d+)*)\.?(\s|$))");
  std::set<std::string> out;
  std::ifstream in(md);
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (!std::regex_search(line, m, h)) continue;
    std::string n = m[1];
    out.insert(n);
    for (std::size_t p = n.rfind('.'); p != std::string::npos; p = n.rfind('.')) {
      n = n.substr(0, p);
      out.insert(n);
    }
  }
  return out;
}

bool isBinary(const std::string& content) {
  return content.find('\0') != std::string::npos;
}

/// Checks every line of the listed files (paths relative to `root`).
std::vector<Finding> scanTree(const fs::path& root, const std::vector<std::string>& files) {
  std::vector<Finding> out;
  std::map<std::string, std::set<std::string>> sections;  // cache per cited document
  const std::regex url(R"([A-Za-z][A-Za-z0-9+.-]*://[^\s)>\]"'`]+)");
  std::smatch m;
  for (const auto& rel : files) {
    const fs::path path = root / rel;
    if (!fs::is_regular_file(path)) continue;
    std::ifstream in(path, std::ios::binary);
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string content = buf.str();
    if (isBinary(content)) continue;
    std::istringstream lines(content);
    std::string line;
    int n = 0;
    while (std::getline(lines, line)) {
      ++n;
      bool maybe_path = false;  // cheap test before the regex
      for (const char* w : {"shared", "/wo" "rk/", "/ro" "ot/", "/mn" "t/", "/ho" "me/", "/Us" "ers/"})
        maybe_path = maybe_path || line.find(w) != std::string::npos;
      if (maybe_path && std::regex_search(line, outsidePathPattern()))
        out.push_back({Finding::Kind::kOutsidePath, rel, n, "path outside the repository", line});
      if (line.find(".md") == std::string::npos) continue;
      const std::string text = std::regex_replace(line, url, " ");  // links to other sites are fine
      for (auto it = std::sregex_iterator(text.begin(), text.end(), markdownPattern());
           it != std::sregex_iterator(); ++it) {
        const std::string cited = (*it)[1].str() + ".md";
        if (cited.front() == '/') {
          out.push_back({Finding::Kind::kOutsidePath, rel, n, "absolute path to " + cited, line});
          continue;
        }
        fs::path target;
        for (const fs::path& c : {root / cited, path.parent_path() / cited}) {
          if (fs::is_regular_file(c)) {
            target = fs::weakly_canonical(c);
            break;
          }
        }
        if (target.empty()) {
          out.push_back({Finding::Kind::kCitation, rel, n, "cites " + cited + ", which is not in the repository", line});
          continue;
        }
        const std::string rest = text.substr(static_cast<std::size_t>(it->position(0) + it->length(0)));
        if (!std::regex_search(rest, m, sectionListPattern())) continue;
        const std::string list = m[1];
        auto& have = sections[target.string()];
        if (have.empty()) have = headingNumbers(target);
        static const std::regex number(R"(\d+(\.\d+)*)");
        for (auto s = std::sregex_iterator(list.begin(), list.end(), number); s != std::sregex_iterator(); ++s)
          if (!have.count(s->str()))
            out.push_back({Finding::Kind::kCitation, rel, n,
                           "cites section " + s->str() + " of " + cited + ", which has no such heading", line});
      }
    }
  }
  return out;
}

/// Files of a source tree without git (an exported tarball): everything except the build
/// folders and hidden entries that .gitignore keeps out of a checkout.
std::vector<std::string> walkedFiles(const fs::path& root) {
  std::vector<std::string> files;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    const bool skip = name.rfind('.', 0) == 0 || name.rfind("build", 0) == 0 || name.rfind("_build", 0) == 0 ||
                      name == "__pycache__";
    if (it->is_directory() && skip) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && name.rfind('.', 0) != 0) files.push_back(fs::relative(it->path(), root).string());
  }
  return files;
}

/// Files of the checkout: tracked ones plus new ones git does not ignore (the whole tree,
/// build folders excepted, when the source is not a git checkout).
std::vector<std::string> repositoryFiles(const fs::path& root) {
  if (!fs::exists(root / ".git")) return walkedFiles(root);
  std::vector<std::string> files;
  const std::string cmd = "git -C '" + root.string() + "' ls-files -z --cached --others --exclude-standard 2>/dev/null";
  if (FILE* p = popen(cmd.c_str(), "r")) {
    std::string name;
    for (int c = std::fgetc(p); c != EOF; c = std::fgetc(p)) {
      if (c == '\0') {
        if (!name.empty()) files.push_back(name);
        name.clear();
      } else {
        name.push_back(static_cast<char>(c));
      }
    }
    pclose(p);
  }
  return files;
}

/// Findings on the checkout this test was built from (scanned once).
const std::vector<Finding>& checkoutFindings() {
  static const std::vector<Finding> findings = [] {
    const fs::path root = SOILBIN_SOURCE_DIR;
    const auto files = repositoryFiles(root);
    if (files.size() < 100u)
      throw std::runtime_error("found only " + std::to_string(files.size()) + " files under " + root.string() +
                               " (git ls-files failed?)");
    return scanTree(root, files);
  }();
  return findings;
}

TEST(RepositoryGuard, NoFileReachesOutsideTheRepository) {
  const auto f = ofKind(checkoutFindings(), Finding::Kind::kOutsidePath);
  EXPECT_TRUE(f.empty()) << f.size() << " lines use a path outside the checkout (file:line: why: text):\n"
                         << describe(f);
}

TEST(RepositoryGuard, EveryCitedDocumentAndSectionIsInTheRepository) {
  const auto f = ofKind(checkoutFindings(), Finding::Kind::kCitation);
  EXPECT_TRUE(f.empty()) << f.size() << " lines cite a document or section the repository does not have"
                         << " (file:line: why: text):\n" << describe(f);
}

// --- self-tests on a planted tree -------------------------------------------------------

/// "<name>.md", spelled so that this source does not cite the document itself.
std::string md(const std::string& name) { return name + ".m" "d"; }

class PlantedTree : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/soilbin_repo_guard_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    root_ = tmpl;
    write(md("docs/PHYSICS"), "# Physics\n## 1. Contacts\n### 1.6 Clumps\n## 5. Calibration\n### 5.3 Residual\n");
    write(md("src/dem/README"), "# dem\n");
  }
  void TearDown() override { fs::remove_all(root_); }
  void write(const std::string& rel, const std::string& text) {
    fs::create_directories((root_ / rel).parent_path());
    std::ofstream(root_ / rel) << text;
  }
  /// Findings for one planted line in a source file.
  std::vector<Finding> scanLine(const std::string& line) {
    write("src/dem/planted.h", "// SPDX-License-Identifier: MIT\n" + line + "\n");
    return scanTree(root_, {"src/dem/planted.h"});
  }
  fs::path root_;
};

TEST_F(PlantedTree, FlagsPathsOutsideTheRepository) {
  const std::string up = "..";
  EXPECT_EQ(scanLine("// data in " + up + "/shared/data/imu/").size(), 1u);
  EXPECT_EQ(scanLine("get_filename_component(D \"${PROJECT_SOURCE_DIR}/" + up + "/shared\" ABSOLUTE)").size(), 1u);
  EXPECT_EQ(scanLine("// Data: " + std::string("shared") + "/data/imu/ read in place").size(), 1u);
  EXPECT_EQ(scanLine("cp " + std::string("/wo") + "rk/main/build/x .").size(), 1u);
  EXPECT_EQ(scanLine("source /ho" + std::string("me/alice/ws/setup.bash")).size(), 1u);
  const auto f = scanLine("x = \"" + std::string("/ro") + "ot/.cache/y\";");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].file, "src/dem/planted.h");
  EXPECT_EQ(f[0].line, 2);
}

TEST_F(PlantedTree, AcceptsScratchPathsAndOrdinaryWords) {
  EXPECT_TRUE(scanLine("cache = \"/tmp/soilbin_twin_beds\";  // scratch, made at run time").empty());
  EXPECT_TRUE(scanLine("std::shared_ptr<State> s;  // shared by the team, $HOME/soilbin_bags").empty());
  EXPECT_TRUE(scanLine("// ../config/dem/bench_scene.yaml and test/data/imu/ stay inside").empty());
  EXPECT_TRUE(scanLine("// https://github.com/x/y/blob/main/" + md("NOTES") + " is another site").empty());
}

TEST_F(PlantedTree, FlagsCitationsOfMissingDocumentsAndSections) {
  EXPECT_EQ(scanLine("/// K1 = 5 R* min(Y) (" + md("PHYSICS") + " 1.1)").size(), 1u);  // bare name
  EXPECT_EQ(scanLine("// see " + md("docs/STYLE") + " §1").size(), 1u);               // no such file
  EXPECT_EQ(scanLine("// " + md("docs/PHYSICS") + " §1.7").size(), 1u);               // no such section
  EXPECT_EQ(scanLine("// " + md("docs/PHYSICS") + " §1.6, §9").size(), 1u);           // one of two
  EXPECT_EQ(scanLine("// " + md("/abs/docs/PHYSICS")).size(), 1u);
  EXPECT_EQ(scanLine("see `" + md("docs/PHYSICS") + "` §1.9").size(), 1u);     // quoted name
  EXPECT_EQ(scanLine("see " + md("docs/PHYSICS") + " (§5.4 residual)").size(), 1u);
}

TEST_F(PlantedTree, AcceptsCitationsThatResolve) {
  EXPECT_TRUE(scanLine("/// union volume (" + md("docs/PHYSICS") + " §1.6)").empty());
  EXPECT_TRUE(scanLine("// " + md("docs/PHYSICS") + " §1.6, §5.3 and §5").empty());
  EXPECT_TRUE(scanLine("// " + md("docs/PHYSICS") + " 1.6").empty());
  EXPECT_TRUE(scanLine("// the folder's " + md("README")).empty());          // next to the citing file
  EXPECT_TRUE(scanLine("// " + md("../../docs/PHYSICS") + " §1").empty());   // relative to the file
  EXPECT_TRUE(scanLine("// " + md("docs/PHYSICS") + ", the physics").empty());  // no section cited
  EXPECT_TRUE(scanLine("see `" + md("docs/PHYSICS") + "` §1.6 and (§5.3)").empty());
}

TEST_F(PlantedTree, WithoutGitTheTreeIsWalkedBuildFoldersExcepted) {
  write("build/devel/x.h", "// " + std::string("..") + "/shared/generated\n");
  write(".cache/y.txt", "z\n");
  const auto files = walkedFiles(root_);
  EXPECT_EQ(std::set<std::string>(files.begin(), files.end()),
            (std::set<std::string>{md("docs/PHYSICS"), md("src/dem/README")}));
}

TEST_F(PlantedTree, SkipsBinaryFiles) {
  const std::string bad = std::string("x\0y ", 4) + ".." + "/shared/z";
  write("data/a.bin", bad);
  EXPECT_TRUE(scanTree(root_, {"data/a.bin"}).empty());
}

}  // namespace
