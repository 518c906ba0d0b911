#include "qaview/memory/image_memory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "core/detail/sqlite.hpp"
#include "memory/detail/sha256.hpp"
#include "qaview/core/atomic_file.hpp"

namespace qaview::memory {

namespace fs = std::filesystem;
namespace sqlite = qaview::detail::sqlite;
using sqlite::Statement;

Validation RetentionOptions::validate() const {
  if (per_viewpoint < 1) return invalid("per_viewpoint", "must be >= 1");
  if (!(max_age_s > 0)) return invalid("max_age_s", "must be > 0 seconds");
  return std::nullopt;
}

Validation MemoryOptions::validate() const {
  if (auto v = nested("retention", retention.validate())) return v;
  if (png_level < 0 || png_level > 9) return invalid("png_level", "must be in [0, 9]");
  if (!(future_tolerance_s >= 0)) return invalid("future_tolerance_s", "must be >= 0 seconds");
  if (busy_timeout_ms < 0) return invalid("busy_timeout_ms", "must be >= 0");
  return std::nullopt;
}

fs::path images_dir_of(const fs::path& memory_path) {
  fs::path p = memory_path;
  p.replace_extension(".images");
  return p;
}

namespace {

constexpr const char* kFormat = "qaview-memory";
constexpr const char* kVersion = "1";
constexpr const char* kColumns =
    "id, viewpoint_id, place_id, vx, vy, vtheta, x, y, theta, time, robot_stamp, m3d_version, source, image, width, "
    "height";

Observation read_row(const Statement& s) {
  Observation o;
  o.id = s.integer(0);
  o.viewpoint_id = static_cast<int>(s.integer(1));
  o.place_id = static_cast<int>(s.integer(2));
  o.viewpoint_x = s.real(3);
  o.viewpoint_y = s.real(4);
  o.viewpoint_theta = s.real(5);
  o.pose = {s.real(6), s.real(7), s.real(8)};
  o.time = s.real(9);
  o.robot_stamp = s.real(10);
  o.m3d_version = s.integer(11);
  o.source = s.text(12);
  o.image = s.text(13);
  o.width = static_cast<int>(s.integer(14));
  o.height = static_cast<int>(s.integer(15));
  return o;
}

/// Writes `bytes` to `path` with POSIX calls (so that every failure, ENOSPC included, is seen),
/// fsyncs it when asked. Throws IoError naming `report` (the final name).
void write_file(const fs::path& path, const std::vector<std::uint8_t>& bytes, bool sync, const fs::path& report) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(report.string(), std::string("cannot create the image: ") + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = n < 0 ? errno : ENOSPC;
      ::close(fd);
      throw IoError(report.string(), std::string("writing the image failed: ") + std::strerror(e));
    }
    done += static_cast<std::size_t>(n);
  }
  if (sync && ::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    throw IoError(report.string(), std::string("flushing the image failed: ") + std::strerror(e));
  }
  if (::close(fd) != 0)
    throw IoError(report.string(), std::string("closing the image failed: ") + std::strerror(errno));
}

void sync_dir(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw IoError(dir.string(), std::string("cannot open the folder: ") + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int e = errno;
  ::close(fd);
  if (rc != 0) throw IoError(dir.string(), std::string("flushing the folder failed: ") + std::strerror(e));
}

bool is_sqlite_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  char header[16] = {};
  in.read(header, 16);
  return in.gcount() == 16 && std::memcmp(header, "SQLite format 3\0", 16) == 0;
}

}  // namespace

struct ImageMemory::Impl {
  fs::path path;
  fs::path images;
  MapIdentity map;
  MemoryOptions options;
  OpenReport report;
  bool writable = false;
  std::optional<sqlite::Connection> db;
  int lock_fd = -1;

  ~Impl() {
    db.reset();                          // closed before the lock goes
    if (lock_fd >= 0) ::close(lock_fd);  // releases the writer lock
  }

  std::string ps() const { return path.string(); }

  std::optional<std::string> meta(const std::string& key) {
    Statement s(*db, "SELECT value FROM meta WHERE key = ?1");
    s.bind(1, key);
    if (!s.step()) return std::nullopt;
    return s.text(0);
  }

  void set_meta(const std::string& key, const std::string& value) {
    Statement s(*db, "INSERT INTO meta(key, value) VALUES(?1, ?2) ON CONFLICT(key) DO UPDATE SET value = ?2");
    s.bind(1, key).bind(2, value);
    s.step();
  }

  bool has_table(const char* name) { return db->has_table(name); }

  void open_db(int flags) {
    db.emplace(ps(), sqlite::Options{flags, options.busy_timeout_ms, true},
               sqlite::classify(ps(), "cannot open the memory"));
  }

  /// The meta table's format, version and map, checked against `expected_hash` (empty: any).
  void check_meta(const std::string& expected_hash) {
    if (!has_table("meta") || !has_table("observations"))
      throw FormatError(ps(), "meta", "not a qaview memory (an SQLite database without its tables)");
    if (meta("format").value_or("") != kFormat)
      throw FormatError(ps(), "meta.format", "not a qaview memory (format '" + meta("format").value_or("") + "')");
    if (meta("version").value_or("") != kVersion)
      throw FormatError(ps(), "meta.version",
                        "unsupported memory version '" + meta("version").value_or("") + "' (this is version 1)");
    map.hash = meta("map_hash").value_or("");
    map.name = meta("map_name").value_or("");
    if (!expected_hash.empty() && map.hash != expected_hash) throw ForeignMapError(ps(), expected_hash, map.hash);
  }

  void create_schema(const MapIdentity& m) {
    sqlite::Transaction tx(*db);
    db->exec(
        "CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
        "CREATE TABLE IF NOT EXISTS observations(id INTEGER PRIMARY KEY AUTOINCREMENT,"
        " viewpoint_id INTEGER NOT NULL, place_id INTEGER NOT NULL, vx REAL NOT NULL, vy REAL NOT NULL,"
        " vtheta REAL NOT NULL, x REAL NOT NULL, y REAL NOT NULL, theta REAL NOT NULL, time REAL NOT NULL,"
        " robot_stamp REAL NOT NULL, m3d_version INTEGER NOT NULL, source TEXT NOT NULL, image TEXT NOT NULL,"
        " width INTEGER NOT NULL, height INTEGER NOT NULL);"
        "CREATE INDEX IF NOT EXISTS observations_viewpoint_time ON observations(viewpoint_id, time);"
        "CREATE INDEX IF NOT EXISTS observations_time ON observations(time);"
        "CREATE INDEX IF NOT EXISTS observations_image ON observations(image);");
    set_meta("format", kFormat);
    set_meta("version", kVersion);
    set_meta("map_hash", m.hash);
    set_meta("map_name", m.name);
    set_meta("m3d_version", "0");
    tx.commit();
  }

  bool referenced(const std::string& image) {
    Statement s(*db, "SELECT 1 FROM observations WHERE image = ?1 LIMIT 1");
    s.bind(1, image);
    return s.step();
  }

  /// Removes temporaries and images no record names; counts records whose image is gone.
  void sweep() {
    std::set<std::string> named;
    {
      Statement s(*db, "SELECT DISTINCT image FROM observations");
      while (s.step()) named.insert(s.text(0));
    }
    std::error_code ec;
    std::set<std::string> present;
    for (const auto& entry : fs::directory_iterator(images, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(".tmp-", 0) == 0) {
        if (fs::remove(entry.path(), ec)) ++report.temporaries_removed;
      } else if (entry.path().extension() == ".png" && !named.count(name)) {
        if (fs::remove(entry.path(), ec)) ++report.orphans_removed;
      } else {
        present.insert(name);
      }
    }
    if (ec) throw IoError(images.string(), "cannot list the images: " + ec.message());
    for (const auto& n : named)
      if (!present.count(n)) ++report.missing_images;
  }

  /// Age policy over the whole memory: records older than max_age_s go, except each viewpoint's latest.
  std::vector<std::string> prune_old(double now) {
    std::vector<std::string> released;
    Statement s(*db, "DELETE FROM observations WHERE time < ?1 AND id NOT IN (SELECT id FROM latest) RETURNING image");
    s.bind(1, now - options.retention.max_age_s);
    while (s.step()) released.push_back(s.text(0));
    return released;
  }

  void remove_released(const std::vector<std::string>& released, const std::string& keep) {
    std::set<std::string> done;
    for (const auto& name : released) {
      if (name == keep || !done.insert(name).second || referenced(name)) continue;
      std::error_code ec;
      fs::remove(images / name, ec);  // a failure leaves an orphan, swept on the next open
    }
  }
};

ImageMemory::ImageMemory(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ImageMemory::ImageMemory(ImageMemory&&) noexcept = default;
ImageMemory& ImageMemory::operator=(ImageMemory&&) noexcept = default;
ImageMemory::~ImageMemory() = default;

ImageMemory ImageMemory::open_writer(const fs::path& path, const MapIdentity& map, const MemoryOptions& options) {
  throw_if_invalid(options.validate(), "MemoryOptions");
  if (map.hash.empty()) throw InvalidArgument("map.hash", "must not be empty");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->images = images_dir_of(path);
  impl->options = options;
  impl->writable = true;
  const fs::path lock = fs::path(path.string() + ".lock");
  impl->lock_fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (impl->lock_fd < 0)
    throw IoError(lock.string(), std::string("cannot create the lock file: ") + std::strerror(errno));
  if (::flock(impl->lock_fd, LOCK_EX | LOCK_NB) != 0)
    throw IoError(lock.string(), "another process is writing this memory (one writer at a time)");
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    // A new memory is made complete under another name and renamed into place, so that a crash
    // while creating it leaves no half-made memory (only the temporary, removed next time).
    const fs::path fresh(path.string() + ".new");
    fs::remove(fresh, ec);
    fs::remove(fresh.string() + "-wal", ec);
    fs::remove(fresh.string() + "-shm", ec);
    {
      Impl maker;
      maker.path = fresh;
      maker.options = options;
      maker.open_db(SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX);
      maker.db->exec("PRAGMA journal_mode=WAL");
      maker.create_schema(map);
    }
    fs::rename(fresh, path, ec);
    if (ec) throw IoError(path.string(), "cannot create the memory: " + ec.message());
    impl->report.created = true;
  }
  if (!is_sqlite_file(path)) throw FormatError(path.string(), "header", "not an SQLite database");
  impl->open_db(SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX);
  {
    Statement wal(*impl->db, "PRAGMA journal_mode=WAL");
    if (!wal.step() || wal.text(0) != "wal") throw IoError(path.string(), "cannot switch the database to WAL mode");
  }
  impl->db->exec("PRAGMA synchronous=NORMAL");
  if (!impl->has_table("meta") && !impl->has_table("observations")) {
    Statement any(*impl->db, "SELECT 1 FROM sqlite_master WHERE type = 'table'");
    if (any.step()) throw FormatError(path.string(), "meta", "not a qaview memory (a database with other tables)");
    throw FormatError(path.string(), "meta", "not a qaview memory (an empty database)");
  }
  impl->check_meta(map.hash);
  // The path driven and the latest record of each viewpoint (added in a later version: created
  // in older memories too; `latest` is kept in the transaction of every record).
  const bool had_latest = impl->has_table("latest");
  impl->db->exec(
      "CREATE TABLE IF NOT EXISTS track(time REAL NOT NULL, x REAL NOT NULL, y REAL NOT NULL, theta REAL NOT NULL);"
      "CREATE INDEX IF NOT EXISTS track_time ON track(time);"
      "CREATE TABLE IF NOT EXISTS latest(viewpoint_id INTEGER PRIMARY KEY, id INTEGER NOT NULL, time REAL NOT NULL);");
  if (!had_latest)
    impl->db->exec(
        "INSERT OR REPLACE INTO latest(viewpoint_id, id, time) SELECT viewpoint_id, id, MAX(time) FROM observations"
        " GROUP BY viewpoint_id");
  fs::create_directories(impl->images, ec);
  if (ec || !fs::is_directory(impl->images))
    throw IoError(impl->images.string(), "cannot create the image folder: " + ec.message());
  impl->sweep();
  std::vector<std::string> released;
  {
    sqlite::Transaction tx(*impl->db);
    released = impl->prune_old(unix_now());
    tx.commit();
  }
  impl->remove_released(released, {});
  return ImageMemory(std::move(impl));
}

ImageMemory ImageMemory::open_reader(const fs::path& path, const std::string& map_hash, const MemoryOptions& options) {
  throw_if_invalid(options.validate(), "MemoryOptions");
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(path.string(), "no such memory");
  if (!is_sqlite_file(path)) throw FormatError(path.string(), "header", "not an SQLite database");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->images = images_dir_of(path);
  impl->options = options;
  impl->open_db(SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX);
  impl->check_meta(map_hash);
  return ImageMemory(std::move(impl));
}

Observation ImageMemory::record(Observation o, const render::Image& image) {
  Impl& m = *impl_;
  if (!m.writable) throw InvalidArgument("memory", m.ps() + " is open read-only");
  if (image.width() < 1 || image.height() < 1) throw InvalidArgument("image", "is empty");
  const double now = unix_now();
  if (!std::isfinite(o.time)) throw InvalidArgument("time", "must be finite");
  if (o.time > now + m.options.future_tolerance_s)
    throw InvalidArgument("time", "is in the future (" + iso8601(o.time) + ", now " + iso8601(now) + ")");
  const std::vector<std::uint8_t> bytes = render::encode_png(image, {m.options.png_level, m.options.png_filter});
  detail::Sha256 sha;
  sha.update(bytes);
  o.image = sha.hex() + ".png";
  o.width = image.width();
  o.height = image.height();
  const fs::path file = m.images / o.image;
  std::error_code ec;
  const bool new_file = !fs::exists(file, ec);
  if (new_file) {
    const fs::path tmp = m.images / (".tmp-" + o.image + "-" + std::to_string(::getpid()));
    try {
      write_file(tmp, bytes, m.options.sync_images, file);
      fs::rename(tmp, file, ec);
      if (ec) throw IoError(file.string(), "renaming the image failed: " + ec.message());
      if (m.options.sync_images) sync_dir(m.images);
    } catch (...) {
      fs::remove(tmp, ec);
      throw;
    }
  }
  std::vector<std::string> released;
  try {
    sqlite::Transaction tx(*m.db);
    {
      Statement s(
          *m.db,
          "INSERT INTO observations(viewpoint_id, place_id, vx, vy, vtheta, x, y, theta, time, robot_stamp,"
          " m3d_version, source, image, width, height) VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15)");
      s.bind(1, o.viewpoint_id).bind(2, o.place_id).bind(3, o.viewpoint_x).bind(4, o.viewpoint_y);
      s.bind(5, o.viewpoint_theta).bind(6, o.pose.x).bind(7, o.pose.y).bind(8, o.pose.theta).bind(9, o.time);
      s.bind(10, o.robot_stamp).bind(11, o.m3d_version).bind(12, o.source).bind(13, o.image);
      s.bind(14, o.width).bind(15, o.height);
      s.step();
    }
    o.id = m.db->last_insert_rowid();
    {
      Statement up(*m.db,
                   "INSERT INTO latest(viewpoint_id, id, time) VALUES(?1, ?2, ?3) ON CONFLICT(viewpoint_id) DO UPDATE"
                   " SET id = excluded.id, time = excluded.time WHERE excluded.time >= latest.time");
      up.bind(1, o.viewpoint_id).bind(2, o.id).bind(3, o.time);
      up.step();
    }
    const auto& r = m.options.retention;
    // The latest per viewpoint stays: keep the newest `per_viewpoint` (1 without history), and
    // drop the older ones past the age limit.
    Statement keep(*m.db,
                   "DELETE FROM observations WHERE viewpoint_id = ?1 AND id NOT IN (SELECT id FROM observations WHERE"
                   " viewpoint_id = ?1 ORDER BY time DESC, id DESC LIMIT ?2) RETURNING image");
    keep.bind(1, o.viewpoint_id).bind(2, r.keep_history ? r.per_viewpoint : 1);
    while (keep.step()) released.push_back(keep.text(0));
    Statement old(*m.db,
                  "DELETE FROM observations WHERE viewpoint_id = ?1 AND time < ?2 AND id NOT IN (SELECT id FROM"
                  " observations WHERE viewpoint_id = ?1 ORDER BY time DESC, id DESC LIMIT 1) RETURNING image");
    old.bind(1, o.viewpoint_id).bind(2, now - r.max_age_s);
    while (old.step()) released.push_back(old.text(0));
    tx.commit();
  } catch (...) {  // rolled back by now
    if (new_file && !m.referenced(o.image)) fs::remove(file, ec);
    throw;
  }
  m.remove_released(released, o.image);
  return o;
}

std::vector<Observation> ImageMemory::latest(std::optional<double> as_of) const {
  const double now = unix_now();
  if (as_of && *as_of > now + impl_->options.future_tolerance_s)
    throw InvalidArgument("at", "is in the future (" + iso8601(*as_of) + ", now " + iso8601(now) + ")");
  std::vector<Observation> out;
  if (!as_of && impl_->has_table("latest")) {  // now: the table the writer keeps
    // In the order of latest's key, each record by its rowid: no sort.
    std::string columns = std::string(" ") + kColumns;
    for (std::size_t at = 0; (at = columns.find(' ', at)) != std::string::npos; at += 3) columns.insert(at + 1, "o.");
    const std::string sql =
        "SELECT" + columns + " FROM latest l JOIN observations o ON o.id = l.id ORDER BY l.viewpoint_id";
    Statement s(*impl_->db, sql.c_str());
    while (s.step()) out.push_back(read_row(s));
    return out;
  }
  // As of a time: SQLite takes the bare columns of a MAX() aggregate from the row holding it.
  const std::string sql = std::string("SELECT ") + kColumns +
                          ", MAX(time) FROM observations WHERE time <= ?1 GROUP BY viewpoint_id ORDER BY viewpoint_id";
  Statement s(*impl_->db, sql.c_str());
  s.bind(1, as_of ? *as_of : std::numeric_limits<double>::max());
  while (s.step()) out.push_back(read_row(s));
  return out;
}

std::vector<Observation> ImageMemory::history(int viewpoint_id) const {
  const std::string sql =
      std::string("SELECT ") + kColumns + " FROM observations WHERE viewpoint_id = ?1 ORDER BY time, id";
  Statement s(*impl_->db, sql.c_str());
  s.bind(1, viewpoint_id);
  std::vector<Observation> out;
  while (s.step()) out.push_back(read_row(s));
  return out;
}

std::vector<Observation> ImageMemory::all() const {
  const std::string sql = std::string("SELECT ") + kColumns + " FROM observations ORDER BY id";
  Statement s(*impl_->db, sql.c_str());
  std::vector<Observation> out;
  while (s.step()) out.push_back(read_row(s));
  return out;
}

void ImageMemory::add_track(std::span<const TrackPoint> points) {
  Impl& m = *impl_;
  if (!m.writable) throw InvalidArgument("memory", m.ps() + " is open read-only");
  if (points.empty()) return;
  const double now = unix_now();
  for (const auto& p : points)
    if (!std::isfinite(p.time) || p.time > now + m.options.future_tolerance_s)
      throw InvalidArgument("time", "a track point's time is not finite or in the future");
  sqlite::Transaction tx(*m.db);
  {
    Statement s(*m.db, "INSERT INTO track(time, x, y, theta) VALUES(?1, ?2, ?3, ?4)");
    for (const auto& p : points) {
      s.bind(1, p.time).bind(2, p.pose.x).bind(3, p.pose.y).bind(4, p.pose.theta);
      s.step();
      s.reset();
    }
  }
  Statement old(*m.db, "DELETE FROM track WHERE time < ?1");
  old.bind(1, now - m.options.retention.max_age_s);
  old.step();
  tx.commit();
}

std::vector<TrackPoint> ImageMemory::track(std::optional<double> as_of) const {
  std::vector<TrackPoint> out;
  if (!impl_->has_table("track")) return out;  // a memory no writer of this version opened
  Statement s(*impl_->db, "SELECT time, x, y, theta FROM track WHERE time <= ?1 ORDER BY time, rowid");
  s.bind(1, as_of ? *as_of : std::numeric_limits<double>::max());
  while (s.step()) out.push_back({s.real(0), {s.real(1), s.real(2), s.real(3)}});
  return out;
}

fs::path ImageMemory::image_path(const Observation& o) const {
  return impl_->images / o.image;
}

render::Image ImageMemory::load_image(const Observation& o) const {
  const fs::path file = image_path(o);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file.string(), "the image of record " + std::to_string(o.id) + " is missing");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return render::decode_png(bytes, file.string());
}

fs::path ImageMemory::m3d_path() const {
  return fs::path(impl_->path.string() + ".m3d.bt");
}

std::int64_t ImageMemory::m3d_version() const {
  const std::string v = impl_->meta("m3d_version").value_or("0");
  try {
    return std::stoll(v);
  } catch (const std::exception&) {
    throw FormatError(impl_->ps(), "meta.m3d_version", "not an integer ('" + v + "')");
  }
}

void ImageMemory::save_m3d(const world::VoxelMap& voxels) {
  if (!impl_->writable) throw InvalidArgument("memory", impl_->ps() + " is open read-only");
  const std::int64_t next = m3d_version() + 1;
  voxels.save(m3d_path());
  impl_->set_meta("m3d_version", std::to_string(next));
}

const fs::path& ImageMemory::path() const noexcept {
  return impl_->path;
}
fs::path ImageMemory::images_dir() const {
  return impl_->images;
}
const MapIdentity& ImageMemory::map() const noexcept {
  return impl_->map;
}
bool ImageMemory::writable() const noexcept {
  return impl_->writable;
}
const OpenReport& ImageMemory::open_report() const noexcept {
  return impl_->report;
}
const MemoryOptions& ImageMemory::options() const noexcept {
  return impl_->options;
}

MemoryStats ImageMemory::stats() const {
  MemoryStats st;
  Statement s(*impl_->db, "SELECT COUNT(*), COUNT(DISTINCT viewpoint_id), COUNT(DISTINCT image) FROM observations");
  if (s.step()) {
    st.records = static_cast<std::size_t>(s.integer(0));
    st.viewpoints = static_cast<std::size_t>(s.integer(1));
    st.images = static_cast<std::size_t>(s.integer(2));
  }
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(impl_->images, ec))
    if (entry.path().extension() == ".png") st.image_bytes += static_cast<std::size_t>(entry.file_size(ec));
  for (const char* suffix : {"", "-wal"}) {
    const fs::path p(impl_->path.string() + suffix);
    if (fs::exists(p, ec)) st.database_bytes += static_cast<std::size_t>(fs::file_size(p, ec));
  }
  return st;
}

}  // namespace qaview::memory
