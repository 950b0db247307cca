#include "output.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace keel::codegen {
namespace fs = std::filesystem;

void writeAll(const std::string& dir, const std::vector<GeneratedFile>& files) {
  fs::path target = fs::absolute(fs::path(dir)).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  const std::string stem = target.filename().string();
  const fs::path tmp = target.parent_path() / ("." + stem + ".tmp." + std::to_string(::getpid()));
  const fs::path old = target.parent_path() / ("." + stem + ".old." + std::to_string(::getpid()));
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec)) throw Refusal(tmp.string() + ": cannot create the temporary directory");
  for (const GeneratedFile& f : files) {
    std::ofstream out(tmp / f.name, std::ios::binary);
    out << f.text;
    out.close();
    if (!out) {
      fs::remove_all(tmp, ec);
      throw Refusal((tmp / f.name).string() + ": write failed");
    }
  }
  if (fs::exists(target)) {
    fs::rename(target, old, ec);
    if (ec) {
      fs::remove_all(tmp, ec);
      throw Refusal(target.string() + ": cannot move the previous output aside");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove_all(tmp, ec);
    throw Refusal(target.string() + ": cannot rename the new output into place");
  }
  fs::remove_all(old, ec);
}

std::string checkAll(const std::string& dir, const std::vector<GeneratedFile>& files) {
  for (const GeneratedFile& f : files) {
    const fs::path p = fs::path(dir) / f.name;
    std::ifstream in(p, std::ios::binary);
    if (!in) return p.string() + ": missing (would be generated)";
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string have = buf.str();
    if (have == f.text) continue;
    std::istringstream a(have), b(f.text);
    std::string la, lb;
    int line = 0;
    while (true) {
      ++line;
      const bool ga = bool(std::getline(a, la)), gb = bool(std::getline(b, lb));
      if (!ga && !gb) break;
      if (ga != gb || la != lb) {
        std::ostringstream os;
        os << p.string() << ":" << line << ": differs from what keel-codegen generates now\n"
           << "  have:  " << (ga ? la : "<end of file>") << "\n  want:  " << (gb ? lb : "<end of file>");
        return os.str();
      }
    }
    return p.string() + ": differs (line endings or trailing bytes)";
  }
  return "";
}

}  // namespace keel::codegen
