#include "sim/recorder.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace coalesce::sim {
namespace fs = std::filesystem;
namespace {

constexpr const char* kBuiltinKeys[] = {"scenario", "seed",      "engine",       "duration",
                                        "steps",    "robots",    "objects",      "warnings",
                                        "events",   "trajectories", "snapshots", "video"};

std::string StripTrailingSlashes(std::string s) {
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

std::FILE* OpenForWriting(const fs::path& path) {
  // "e": close-on-exec, so the ffmpeg child does not inherit our files.
  std::FILE* f = std::fopen(path.c_str(), "wbe");
  if (f == nullptr) {
    throw std::runtime_error(path.string() + ": cannot open for writing: " + std::strerror(errno));
  }
  return f;
}

void WriteText(std::FILE* f, const std::string& text, const std::string& name) {
  if (std::fwrite(text.data(), 1, text.size(), f) != text.size()) {
    throw std::runtime_error(name + ": write failed: " + std::strerror(errno));
  }
}

// Ids are identifiers in practice; quote any that would break a CSV field.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

JsonValue PoseJson(const Pose2& p) { return JsonValue::Array({p.x, p.y, p.theta}); }

}  // namespace

Recorder::Recorder(const std::string& out_dir, const RunInfo& info, const RecorderOptions& options)
    : out_dir_(StripTrailingSlashes(out_dir)), info_(info), options_(options) {
  if (out_dir_.empty()) throw std::runtime_error("recorder: the output folder name is empty");
  staging_dir_ = out_dir_ + ".partial-" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(staging_dir_, ec);
  if (!fs::create_directories(staging_dir_, ec) || ec) {
    throw std::runtime_error(staging_dir_ + ": cannot create the staging folder: " +
                             (ec ? ec.message() : std::string("already exists")));
  }
  try {
    events_ = OpenForWriting(fs::path(staging_dir_) / "events.jsonl");
    trajectories_ = OpenForWriting(fs::path(staging_dir_) / "trajectories.csv");
    WriteText(trajectories_, "t,id,x,y,theta\n", "trajectories.csv");
  } catch (...) {
    Abort();
    throw;
  }
}

Recorder::~Recorder() {
  if (!committed_ && !kept_) Abort();
}

void Recorder::Keep() {
  if (committed_ || aborted_ || kept_) return;
  kept_ = true;
  CloseFiles();
  if (video_) {
    video_->Close();
    video_.reset();
  }
}

void Recorder::CloseFiles() {
  if (events_ != nullptr) std::fclose(events_);
  if (trajectories_ != nullptr) std::fclose(trajectories_);
  events_ = trajectories_ = nullptr;
}

void Recorder::Abort() {
  if (committed_ || aborted_) return;
  aborted_ = true;
  CloseFiles();
  if (video_) {
    video_->Close();
    video_.reset();
  }
  std::error_code ec;
  fs::remove_all(staging_dir_, ec);
}

void Recorder::Record(double time, const std::vector<BodyState>& bodies) {
  if (committed_ || aborted_) throw std::logic_error("Recorder::Record after Commit or Abort");
  if (record_calls_ > 0 && bodies.size() != body_count_) {
    throw std::logic_error("Recorder::Record: " + std::to_string(bodies.size()) +
                           " bodies, the run started with " + std::to_string(body_count_));
  }
  body_count_ = bodies.size();
  motion_.Track(bodies);
  ++record_calls_;
  last_record_time_ = time;

  const bool due = options_.trajectory_rate <= 0 ||
                   time + 1e-9 >= static_cast<double>(next_sample_) / options_.trajectory_rate;
  if (!due) return;
  if (options_.trajectory_rate > 0) {
    // Skip samples a coarse caller stepped over, so rows never bunch up.
    next_sample_ = static_cast<std::int64_t>(std::floor((time + 1e-9) * options_.trajectory_rate)) + 1;
  }
  std::string rows;
  char line[256];
  for (const int body : motion_.tracked()) {
    const BodyState& b = bodies[body];
    std::snprintf(line, sizeof line, "%.6f,", time);
    rows += line;
    rows += CsvField(b.id);
    // Nine decimals (nanometres, nanoradians) carry every step's motion; a
    // fixed format keeps the text identical for identical states.
    std::snprintf(line, sizeof line, ",%.9f,%.9f,%.9f\n", b.pose.x, b.pose.y, b.pose.theta);
    rows += line;
  }
  WriteText(trajectories_, rows, staging_dir_ + "/trajectories.csv");
}

void Recorder::Event(double time, const std::string& type, const JsonValue& fields) {
  if (committed_ || aborted_) throw std::logic_error("Recorder::Event after Commit or Abort");
  if (fields.type() != JsonValue::Type::kNull && !fields.IsObject()) {
    throw std::invalid_argument("Recorder::Event: fields of '" + type + "' must be an object");
  }
  if (fields.Find("t") != nullptr || fields.Find("type") != nullptr) {
    throw std::invalid_argument("Recorder::Event: fields of '" + type + "' use a reserved key");
  }
  if (time < last_event_time_) {
    throw std::logic_error("Recorder::Event: '" + type + "' at t=" + JsonWriter::FormatNumber(time) +
                           " after an event at t=" + JsonWriter::FormatNumber(last_event_time_));
  }
  last_event_time_ = time;
  JsonWriter out;
  out.BeginObject().Key("t").Number(time).Key("type").String(type);
  for (std::size_t i = 0; i < fields.keys().size(); ++i) {
    out.Key(fields.keys()[i]);
    fields.items()[i].Write(out);
  }
  out.EndObject();
  WriteText(events_, out.str() + "\n", staging_dir_ + "/events.jsonl");
}

void Recorder::AddWarning(const std::string& warning) { warnings_.push_back(warning); }

void Recorder::SetSection(const std::string& name, JsonValue value) {
  for (const char* key : kBuiltinKeys) {
    if (name == key) throw std::invalid_argument("Recorder::SetSection: '" + name + "' is built in");
  }
  for (std::size_t i = 0; i < section_names_.size(); ++i) {
    if (section_names_[i] == name) {
      sections_[i] = std::move(value);
      return;
    }
  }
  section_names_.push_back(name);
  sections_.push_back(std::move(value));
}

void Recorder::SetRunTotals(double duration, std::int64_t steps) {
  totals_set_ = true;
  duration_ = duration;
  steps_ = steps;
}

std::string Recorder::SnapshotName(double time) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "snapshots/t%07.2f.png", time);
  return buf;
}

std::string Recorder::WriteSnapshot(double time, const Image& image) {
  if (committed_ || aborted_) throw std::logic_error("Recorder::WriteSnapshot after Commit or Abort");
  const std::string name = SnapshotName(time);
  const fs::path path = fs::path(staging_dir_) / name;
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) throw std::runtime_error(path.parent_path().string() + ": cannot create: " + ec.message());
  WritePng(path.string(), image, options_.png_compression);
  bool listed = false;
  for (const std::string& s : snapshots_) listed = listed || s == name;
  if (!listed) snapshots_.push_back(name);
  return name;
}

bool Recorder::AddVideoFrame(const Image& frame) {
  if (committed_ || aborted_) throw std::logic_error("Recorder::AddVideoFrame after Commit or Abort");
  if (!video_) {
    video_ = std::make_unique<VideoWriter>((fs::path(staging_dir_) / "video.mp4").string(),
                                           frame.width, frame.height, options_.video);
    video_ok_ = true;
  }
  if (!video_ok_) return false;
  if (!video_->WriteFrame(frame)) {
    video_ok_ = false;
    warnings_.push_back("video: " + video_->error());
    return false;
  }
  return true;
}

std::string Recorder::SummaryJson() const {
  JsonWriter out(/*pretty=*/true);
  out.BeginObject();
  out.Key("scenario").String(info_.scenario);
  out.Key("seed").Int(static_cast<long long>(info_.seed));
  out.Key("engine").String(info_.engine);
  out.Key("duration").Number(totals_set_ ? duration_ : last_record_time_);
  out.Key("steps").Int(totals_set_ ? steps_ : std::max<std::int64_t>(0, record_calls_ - 1));
  out.Key("robots").BeginArray();
  for (const BodyMotion& m : motion_.motions()) {
    if (m.kind != BodyKind::kRobot) continue;
    out.BeginObject().Key("id").String(m.id).Key("distance").Number(m.distance);
    out.Key("final_pose");
    PoseJson(m.last).Write(out);
    out.EndObject();
  }
  out.EndArray();
  out.Key("objects").BeginArray();
  for (const BodyMotion& m : motion_.motions()) {
    if (m.kind != BodyKind::kObject) continue;
    out.BeginObject().Key("id").String(m.id);
    out.Key("displacement").Number(m.displacement);
    out.Key("rotation").Number(m.rotation);
    out.Key("rotation_deg").Number(m.rotation * 180.0 / M_PI);
    out.Key("distance").Number(m.distance);
    out.Key("final_pose");
    PoseJson(m.last).Write(out);
    out.EndObject();
  }
  out.EndArray();
  out.Key("warnings").BeginArray();
  for (const std::string& w : warnings_) out.String(w);
  out.EndArray();
  out.Key("events").String("events.jsonl");
  out.Key("trajectories").String("trajectories.csv");
  out.Key("snapshots").BeginArray();
  for (const std::string& s : snapshots_) out.String(s);
  out.EndArray();
  out.Key("video");
  if (video_ && video_ok_) {
    out.String("video.mp4");
  } else {
    out.Null();
  }
  for (std::size_t i = 0; i < section_names_.size(); ++i) {
    out.Key(section_names_[i]);
    sections_[i].Write(out);
  }
  out.EndObject();
  return out.str() + "\n";
}

void Recorder::Commit() {
  if (committed_) return;
  if (aborted_) throw std::logic_error("Recorder::Commit after Abort");
  const bool events_ok = std::fclose(events_) == 0;
  const bool traj_ok = std::fclose(trajectories_) == 0;
  events_ = trajectories_ = nullptr;
  if (!events_ok || !traj_ok) {
    throw std::runtime_error(staging_dir_ + ": cannot complete " +
                             std::string(events_ok ? "trajectories.csv" : "events.jsonl") + ": " +
                             std::strerror(errno));
  }
  if (video_) {
    const int status = video_->Close();
    if (status != 0 && video_ok_) {
      video_ok_ = false;
      warnings_.push_back("video: " + video_->error());
    }
    if (!video_ok_) {
      std::error_code ec;
      fs::remove(fs::path(staging_dir_) / "video.mp4", ec);
    }
  }
  {
    const fs::path path = fs::path(staging_dir_) / "summary.json";
    std::FILE* f = OpenForWriting(path);
    const std::string text = SummaryJson();
    const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) != 0 || !wrote) {
      throw std::runtime_error(path.string() + ": write failed: " + std::strerror(errno));
    }
  }
  // Move an existing output aside first so that at no moment is there a
  // mixture of old and new files under <out>.
  std::error_code ec;
  const fs::path old = out_dir_ + ".old-" + std::to_string(::getpid());
  const bool had_old = fs::exists(out_dir_, ec);
  if (had_old) {
    fs::remove_all(old, ec);
    fs::rename(out_dir_, old, ec);
    if (ec) throw std::runtime_error(out_dir_ + ": cannot replace the existing output: " + ec.message());
  }
  fs::rename(staging_dir_, out_dir_, ec);
  if (ec) {
    std::error_code ignored;
    if (had_old) fs::rename(old, out_dir_, ignored);
    throw std::runtime_error(staging_dir_ + ": cannot rename to " + out_dir_ + ": " + ec.message());
  }
  committed_ = true;
  if (had_old) fs::remove_all(old, ec);
}

}  // namespace coalesce::sim
