// A folder of curves (app/curve_batch.hpp): the files, the pool of threads, the table.
#include "app/curve_batch.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "app/progress_line.hpp"
#include "app/run_folder.hpp"
#include "io/import_formats.hpp"
#include "io/results_writer.hpp"

namespace afm::app {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

std::string number_cell(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// RFC 4180: quoted when it holds a comma, a quote or a line break; one line.
std::string text_cell(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q(1, '"');
  for (char c : s) {
    if (c == '"') q.push_back('"');
    q.push_back(c);
  }
  q.push_back('"');
  return q;
}

std::string cell(const nlohmann::json& v) {
  if (v.is_number()) return number_cell(v.get<double>());
  if (v.is_string()) return text_cell(io::finite_text(v.get<std::string>()));
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  return "";
}

nlohmann::json field(const nlohmann::json& record, const std::string& key, const char* sub = nullptr) {
  const auto it = record.find(key);
  if (it == record.end()) return nullptr;
  if (!sub) return *it;
  if (!it->is_object() || !it->contains(sub)) return nullptr;
  return (*it)[sub];
}

bool is_property(const nlohmann::json& v) { return v.is_object() && v.contains("value") && v.contains("stderr"); }

/// `properties`, then the further {value, stderr} objects of the records, by name.
std::vector<std::string> property_columns(const std::vector<nlohmann::json>& records, std::vector<std::string> properties) {
  std::set<std::string> more;
  for (const auto& r : records)
    for (const auto& [k, v] : r.items())
      if (is_property(v) && std::find(properties.begin(), properties.end(), k) == properties.end()) more.insert(k);
  properties.insert(properties.end(), more.begin(), more.end());
  return properties;
}

nlohmann::json failure(const std::string& status, const std::string& reason) {
  return {{"status", status}, {"reason", io::finite_text(reason)}};
}

/// One curve: read, then the job; an exception is the row's status and reason.
nlohmann::json run_one(const BatchSpec& spec, const BatchFile& f, const CurveReader& read, const CurveJob& job) {
  analysis::DeformationData data;
  try {
    data = read(f.path);
  } catch (const std::exception& e) {
    const bool unidentified = !spec.format_given && io::detail::detect_format(f.path).empty();
    return failure(unidentified ? kSkipped : "unreadable", e.what());
  }
  try {
    return job(data);
  } catch (const std::exception& e) {
    return failure("failed", e.what());
  }
}

std::string time_left(double elapsed, std::size_t done, std::size_t total) {
  if (done == 0) return "?";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f s", elapsed / static_cast<double>(done) * static_cast<double>(total - done));
  return buf;
}

} // namespace

std::optional<std::vector<BatchFile>> batch_files(const std::vector<std::string>& data) {
  if (data.empty()) throw std::invalid_argument("DATA: no file or folder given");
  for (const std::string& d : data)
    if (!fs::exists(d)) throw std::invalid_argument("DATA " + d + ": no such file or folder");
  std::vector<BatchFile> files;
  if (data.size() == 1) {
    if (!fs::is_directory(data[0])) return std::nullopt;
    for (const auto& e : fs::directory_iterator(data[0])) {
      const std::string name = e.path().filename().string();
      if (name.empty() || name[0] == '.' || !e.is_regular_file()) continue;
      files.push_back({name, e.path()});
    }
    if (files.empty())
      throw std::invalid_argument("DATA " + data[0] + ": the folder holds no file (hidden files and subfolders are not read)");
  } else {
    for (const std::string& d : data) {
      if (fs::is_directory(d))
        throw std::invalid_argument("DATA " + d + ": a folder among several DATA; give one folder, or files");
      files.push_back({d, fs::path(d)});
    }
  }
  std::sort(files.begin(), files.end(), [](const BatchFile& a, const BatchFile& b) { return a.name < b.name; });
  for (std::size_t i = 1; i < files.size(); ++i)
    if (files[i].name == files[i - 1].name) throw std::invalid_argument("DATA " + files[i].name + ": given twice");
  return files;
}

std::vector<std::string> batch_columns(const std::vector<nlohmann::json>& records, const std::vector<std::string>& properties,
                                       const std::vector<std::string>& metrics) {
  std::vector<std::string> cols{"file", "status", "reason"};
  for (const auto& p : property_columns(records, properties)) cols.push_back(p), cols.push_back(p + "_stderr");
  cols.insert(cols.end(), metrics.begin(), metrics.end());
  return cols;
}

std::string batch_csv(const std::vector<nlohmann::json>& records, const std::vector<std::string>& properties,
                      const std::vector<std::string>& metrics) {
  const std::vector<std::string> props = property_columns(records, properties);
  std::string out;
  for (const auto& c : batch_columns(records, properties, metrics)) out += (out.empty() ? "" : ",") + c;
  out += "\n";
  for (const auto& r : records) {
    std::vector<nlohmann::json> cells{field(r, "file"), field(r, "status"), field(r, "reason")};
    for (const auto& p : props) cells.push_back(field(r, p, "value")), cells.push_back(field(r, p, "stderr"));
    for (const auto& m : metrics) cells.push_back(field(r, m));
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i) out.push_back(',');
      out.append(cell(cells[i]));
    }
    out.push_back('\n');
  }
  return out;
}

int run_batch(const BatchSpec& spec, const std::vector<BatchFile>& files, const CurveReader& read, const CurveJob& job) {
  if (spec.threads < 0)
    throw std::invalid_argument("--threads " + std::to_string(spec.threads) + ": allowed: 1 or more (0: the machine's " +
                                std::to_string(std::max(1u, std::thread::hardware_concurrency())) + ")");
  if (spec.data.size() == 1 && fs::exists(spec.out) && fs::equivalent(spec.out, spec.data[0]))
    throw std::invalid_argument("--out " + spec.out + " is the DATA folder: its tables would be read as curves next time; "
                                "choose another folder");
  RunFolder folder(spec.out, {spec.table + ".csv", spec.table + ".json"});
  const std::size_t n = files.size();
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads = static_cast<int>(std::min<std::size_t>(spec.threads > 0 ? spec.threads : hw, n));
  if (!spec.quiet)
    std::printf("afmshell %s: %zu files on %d thread%s\n", spec.command.c_str(), n, threads, threads == 1 ? "" : "s");

  const auto t0 = Clock::now();
  std::vector<nlohmann::json> records(n);
  std::mutex mutex;
  std::size_t done = 0, not_ok = 0;
  ProgressLine progress(!spec.quiet && isatty(STDERR_FILENO), 0.0);
  const auto is_ok = [&](const nlohmann::json& r) {
    const auto s = field(r, "status");
    return s.is_string() &&
           std::find(spec.ok_status.begin(), spec.ok_status.end(), s.get<std::string>()) != spec.ok_status.end();
  };
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t k; (k = next++) < n;) {
      const auto c0 = Clock::now();
      nlohmann::json r = run_one(spec, files[k], read, job);
      nlohmann::json record = {{"file", files[k].name}, {"path", files[k].path.string()}};
      record.update(r);
      record["seconds"] = std::chrono::duration<double>(Clock::now() - c0).count();
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (!is_ok(record) && record["status"] != kSkipped) ++not_ok;
      records[k] = std::move(record);
      const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      char line[200];
      std::snprintf(line, sizeof line, "%s: %zu/%zu curves (%zu not ok), ~%s left", spec.command.c_str(), done, n, not_ok,
                    time_left(elapsed, done, n).c_str());
      progress.show(line);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  const double secs = std::chrono::duration<double>(Clock::now() - t0).count();

  std::map<std::string, int> counts;
  std::size_t curves = 0, ok = 0; // files that are DATA, and those done
  for (const auto& r : records) {
    const std::string s = r["status"].get<std::string>();
    ++counts[s];
    if (s != kSkipped) ++curves;
    if (is_ok(r)) ++ok;
  }
  const std::string csv = batch_csv(records, spec.properties, spec.metrics);
  nlohmann::json j;
  j["command"] = spec.command;
  j["case"] = spec.case_path;
  j["data"] = spec.data;
  j["settings"] = spec.settings;
  j["columns"] = batch_columns(records, spec.properties, spec.metrics);
  j["files"] = n;
  j["counts"] = counts;
  j["threads"] = threads;
  j["seconds"] = secs;
  j["curves"] = records;
  io::write_text_atomically(folder.path(spec.table + ".csv"), csv);
  io::write_text_atomically(folder.path(spec.table + ".json"), j.dump(2) + "\n");
  folder.commit();
  const bool all_ok = curves > 0 && ok == curves;
  if (!spec.quiet) {
    std::printf("  %zu files:", n);
    for (const auto& [s, c] : counts) std::printf(" %d %s", c, s.c_str());
    std::printf(" (%.1f s)\n", secs);
    for (const auto& r : records)
      if (!is_ok(r))
        std::printf("  %s: %s: %s\n", r["file"].get<std::string>().c_str(), r["status"].get<std::string>().c_str(),
                    io::finite_text(r["reason"].get<std::string>()).c_str());
    std::printf("  wrote %s/%s.csv, %s.json\n", folder.dir().c_str(), spec.table.c_str(), spec.table.c_str());
  } else if (!all_ok) {
    std::fprintf(stderr, "afmshell %s: %zu of %zu curves not ok (%s/%s.csv says why)\n", spec.command.c_str(),
                 curves - ok, curves, folder.dir().c_str(), spec.table.c_str());
  }
  return all_ok ? 0 : 3;
}

} // namespace afm::app
