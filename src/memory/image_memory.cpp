#include "qaview/memory/image_memory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include "core/detail/sqlite.hpp"
#include "memory/detail/image_folder.hpp"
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

using detail::ImageFolder;

/// The largest image file read back, bytes (a 4096 x 4096 RGB image unfiltered is 48 MiB).
constexpr std::size_t kMaxImageBytes = std::size_t{256} << 20;

std::string errno_text() {
  return std::strerror(errno);
}

/// The path with its symbolic links resolved (its folder's, when it does not exist yet), so that
/// every name of one database finds the same lock, images and M3D.
fs::path resolved(const fs::path& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  if (ec) return path;
  const fs::path r = fs::weakly_canonical(absolute, ec);
  return ec ? absolute : r;
}

/// Checks that `fd` (the database, opened) is a regular file with SQLite's header. Throws
/// IoError / FormatError naming `name`.
void check_database_fd(int fd, const std::string& name) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw IoError(name, "cannot read the memory: " + errno_text());
  if (!S_ISREG(st.st_mode)) throw IoError(name, "not a regular file (a FIFO, device or folder)");
  char header[16] = {};
  if (::pread(fd, header, 16, 0) != 16 || std::memcmp(header, "SQLite format 3\0", 16) != 0)
    throw FormatError(name, "header", "not an SQLite database");
}

/// Opens the database file read-only without blocking (a FIFO is refused at once) and checks it
/// as check_database_fd(); the caller closes it. Throws IoError naming `name` when it cannot.
int open_database_fd(const fs::path& file, const std::string& name) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw IoError(name, "cannot open the memory: " + errno_text());
  try {
    check_database_fd(fd, name);
  } catch (...) {
    ::close(fd);
    throw;
  }
  return fd;
}

/// 128 random bits as hex: the token a memory and the marker of its image folder share.
std::string random_token() {
  std::random_device rd;
  std::string out;
  static constexpr char kHex[] = "0123456789abcdef";
  for (int k = 0; k < 4; ++k) {
    const std::uint32_t v = rd();
    for (int b = 0; b < 8; ++b) out += kHex[(v >> (4 * b)) & 0xF];
  }
  return out;
}

std::string marker_text(const std::string& token) {
  return std::string("qaview-memory images\n") + token + "\n";
}

/// Whether the process `pid` is gone (so that a file named after it is a leftover).
bool process_gone(long pid) {
  return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

/// Removes the leftovers of a crash while creating the memory `real` (`NAME.new-PID`, and its
/// `-wal`, `-shm`, `-journal`, of a process that is gone): regular files of that form only.
void sweep_creation_leftovers(const fs::path& real) {
  const std::string prefix = real.filename().string() + ".new-";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(real.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    std::string rest = name.substr(prefix.size());
    for (const char* suffix : {"-wal", "-shm", "-journal"})
      if (rest.size() > std::strlen(suffix) &&
          rest.compare(rest.size() - std::strlen(suffix), std::string::npos, suffix) == 0)
        rest.resize(rest.size() - std::strlen(suffix));
    if (rest.empty() || rest.size() > 9 || rest.find_first_not_of("0123456789") != std::string::npos) continue;
    std::error_code e2;
    if (process_gone(std::stol(rest)) && entry.is_regular_file(e2) && !entry.is_symlink(e2))
      fs::remove(entry.path(), e2);
  }
}

}  // namespace

struct ImageMemory::Impl {
  fs::path path;    // as given (errors name it)
  fs::path real;    // resolved: the lock, the images and the M3D are named after it
  fs::path images;  // images_dir_of(real)
  MapIdentity map;
  MemoryOptions options;
  OpenReport report;
  bool writable = false;
  std::optional<sqlite::Connection> db;
  mutable ImageFolder folder;  // a reader opens it when it first needs it
  int lock_fd = -1;            // the lock file, flock-ed (writer)
  bool lock_made = false;      // this writer created the lock file
  int db_fd = -1;              // the database file itself, flock-ed (writer; hard links share it)

  ~Impl() { release(); }

  /// Closes the database, then drops the locks; `refused`: removes the lock file this writer
  /// made (a refused memory leaves none).
  void release(bool refused = false) {
    db.reset();  // closed before the locks go
    if (db_fd >= 0) ::close(db_fd);
    db_fd = -1;
    if (lock_fd >= 0) {
      if (refused && lock_made) ::unlink(lock_path().c_str());  // still locked: no other writer has it
      ::close(lock_fd);
    }
    lock_fd = -1;
  }

  fs::path lock_path() const { return fs::path(real.string() + ".lock"); }

  /// open_writer() once the lock is held: creates or opens, checks, sweeps.
  void open_writer(const MapIdentity& m);

  /// Takes the lock file's exclusive flock, creating the file when absent.
  void lock() {
    const fs::path file = lock_path();
    for (int attempt = 0; attempt < 3; ++attempt) {
      int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
      const bool made = fd >= 0;
      if (fd < 0 && errno == EEXIST) fd = ::open(file.c_str(), O_RDWR | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
      if (fd < 0) throw IoError(file.string(), "cannot create the lock file: " + errno_text());
      struct stat held {
      }, named{};
      if (::fstat(fd, &held) != 0 || !S_ISREG(held.st_mode)) {
        ::close(fd);
        throw IoError(file.string(), "the lock file is not a regular file");
      }
      if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        ::close(fd);
        throw IoError(file.string(), "another process is writing this memory (one writer at a time)");
      }
      // A refused writer may have removed the file between the open and the lock: hold the one
      // that is in place.
      if (::stat(file.c_str(), &named) == 0 && named.st_ino == held.st_ino && named.st_dev == held.st_dev) {
        lock_fd = fd;
        lock_made = made;
        return;
      }
      ::close(fd);
    }
    throw IoError(file.string(), "the lock file keeps being replaced");
  }

  /// Opens the database file and takes its own flock (so that a hard link is no second memory).
  void lock_database() {
    db_fd = open_database_fd(real, ps());
    if (::flock(db_fd, LOCK_EX | LOCK_NB) != 0)
      throw IoError(ps(), "another process is writing this memory (one writer at a time)");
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
    db.emplace(real.string(), sqlite::Options{flags, options.busy_timeout_ms, true},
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

  void create_schema(const MapIdentity& m, const std::string& token) {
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
    set_meta("images_marker", token);
    tx.commit();
  }

  bool referenced(const std::string& image) {
    Statement s(*db, "SELECT 1 FROM observations WHERE image = ?1 LIMIT 1");
    s.bind(1, image);
    return s.step();
  }

  /// Opens the image folder (making it when absent) and checks it is this memory's: its marker
  /// holds the token of meta.images_marker. A folder without a marker is adopted only when it is
  /// empty (a crash between making it and marking it) or the memory predates the markers
  /// (`legacy`: its orphans are then kept, not swept). Throws IoError naming the folder.
  void open_folder(bool legacy) {
    folder = ImageFolder::open(images, true);
    std::string token = meta("images_marker").value_or("");
    const auto found = folder.marker();
    if (found && (legacy || *found != marker_text(token)))
      throw IoError(images.string(), "the image folder belongs to another memory (its " +
                                         std::string(detail::kFolderMarker) + " differs): refusing to use it");
    if (!found) {
      // A marker's temporary is this memory's own (a crash while marking): removed, not counted.
      std::vector<std::string> names;
      for (std::string& n : folder.names())
        if (n.rfind(std::string(detail::kFolderMarker) + ".tmp-", 0) != 0)
          names.push_back(std::move(n));
        else
          folder.remove(n);
      if (!legacy && !folder.made() && !names.empty())
        throw IoError(images.string(), "the image folder was not made by this memory (it has no " +
                                           std::string(detail::kFolderMarker) + "): refusing to adopt it");
      if (legacy) {
        token = random_token();
        set_meta("images_marker", token);
      }
      folder.write_marker(marker_text(token));
    }
  }

  /// Removes temporaries and images no record names (of the memory's name forms, regular files,
  /// in its own folder; `keep_orphans`: only counted); counts records whose image is gone.
  void sweep(bool keep_orphans) {
    std::set<std::string> named;
    {
      Statement s(*db, "SELECT DISTINCT image FROM observations");
      while (s.step()) named.insert(s.text(0));
    }
    std::set<std::string> present;
    for (const std::string& name : folder.names()) {
      if (detail::is_temporary_name(name)) {
        if (folder.remove(name)) ++report.temporaries_removed;
      } else if (detail::is_image_name(name) && folder.kind(name) == ImageFolder::Kind::regular) {
        if (named.count(name))
          present.insert(name);
        else if (!keep_orphans && folder.remove(name))
          ++report.orphans_removed;
      }
    }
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
      if (name == keep || !detail::is_image_name(name) || !done.insert(name).second || referenced(name)) continue;
      folder.remove(name);  // a failure leaves an orphan, swept on the next open
    }
  }

  /// The image folder, opened when a reader first needs it. Throws IoError naming the folder.
  const ImageFolder& open_folder_for_reading() const {
    if (!folder.is_open()) folder = ImageFolder::open(images, false);
    return folder;
  }

  /// Throws FormatError naming the database for a record whose image is not a name of this memory.
  void check_image_name(const Observation& o) const {
    if (!detail::is_image_name(o.image))
      throw FormatError(ps(), "observations.image",
                        "record " + std::to_string(o.id) + " names '" + o.image +
                            "', not an image of this memory (<sha256>.png in its image folder)");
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
  impl->real = resolved(path);
  impl->images = images_dir_of(impl->real);
  impl->options = options;
  impl->writable = true;
  impl->lock();
  try {
    impl->open_writer(map);
  } catch (...) {
    impl->release(true);
    throw;
  }
  return ImageMemory(std::move(impl));
}

void ImageMemory::Impl::open_writer(const MapIdentity& m) {
  const std::string name = ps();
  struct stat st {};
  if (::lstat(real.c_str(), &st) != 0) {
    if (errno != ENOENT) throw IoError(name, "cannot open the memory: " + errno_text());
    // A new memory takes no folder of its images' name that holds anything (files it would
    // sweep as orphans): it did not make them.
    std::error_code ec;
    const fs::file_status images_status = fs::symlink_status(images, ec);
    if (fs::exists(images_status) && (!fs::is_directory(images_status) || !fs::is_empty(images, ec) || ec))
      throw IoError(images.string(),
                    "exists, and was not made by this memory (a new one): refusing to use it; move "
                    "it away or choose another name for the memory");
    // Made complete under another name and renamed into place, so that a crash while creating
    // it leaves no half-made memory (only the temporary, removed next time).
    sweep_creation_leftovers(real);
    const fs::path fresh(real.string() + ".new-" + std::to_string(::getpid()));
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(fresh.string() + suffix, ec);
    {
      Impl maker;
      maker.path = fresh;
      maker.real = fresh;
      maker.options = options;
      maker.open_db(SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX);
      maker.db->exec("PRAGMA journal_mode=WAL");
      maker.create_schema(m, random_token());
    }
    fs::rename(fresh, real, ec);
    if (ec) throw IoError(name, "cannot create the memory: " + ec.message());
    report.created = true;
  }
  lock_database();
  open_db(SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX);
  {
    Statement wal(*db, "PRAGMA journal_mode=WAL");
    if (!wal.step() || wal.text(0) != "wal") throw IoError(name, "cannot switch the database to WAL mode");
  }
  db->exec("PRAGMA synchronous=NORMAL");
  if (!has_table("meta") && !has_table("observations")) {
    Statement any(*db, "SELECT 1 FROM sqlite_master WHERE type = 'table'");
    if (any.step()) throw FormatError(name, "meta", "not a qaview memory (a database with other tables)");
    throw FormatError(name, "meta", "not a qaview memory (an empty database)");
  }
  check_meta(m.hash);
  // The path driven and the latest record of each viewpoint (added in a later version: created
  // in older memories too; `latest` is kept in the transaction of every record).
  const bool had_latest = has_table("latest");
  db->exec(
      "CREATE TABLE IF NOT EXISTS track(time REAL NOT NULL, x REAL NOT NULL, y REAL NOT NULL, theta REAL NOT NULL);"
      "CREATE INDEX IF NOT EXISTS track_time ON track(time);"
      "CREATE TABLE IF NOT EXISTS latest(viewpoint_id INTEGER PRIMARY KEY, id INTEGER NOT NULL, time REAL NOT NULL);");
  if (!had_latest)
    db->exec(
        "INSERT OR REPLACE INTO latest(viewpoint_id, id, time) SELECT viewpoint_id, id, MAX(time) FROM observations"
        " GROUP BY viewpoint_id");
  // Memories made before the folder markers: their folder is adopted, its orphans kept once.
  const bool legacy = !meta("images_marker");
  open_folder(legacy);
  sweep(legacy);
  std::vector<std::string> released;
  {
    sqlite::Transaction tx(*db);
    released = prune_old(unix_now());
    tx.commit();
  }
  remove_released(released, {});
}

ImageMemory ImageMemory::open_reader(const fs::path& path, const std::string& map_hash, const MemoryOptions& options) {
  throw_if_invalid(options.validate(), "MemoryOptions");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->real = resolved(path);
  impl->images = images_dir_of(impl->real);
  impl->options = options;
  struct stat st {};
  if (::stat(impl->real.c_str(), &st) != 0) throw IoError(path.string(), "no such memory");
  ::close(open_database_fd(impl->real, impl->ps()));
  try {
    impl->open_db(SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX);
    impl->check_meta(map_hash);
  } catch (const FormatError&) {
    throw;
  } catch (const IoError&) {
    // A read-only copy (a folder or medium this process cannot write) without its `-shm`: WAL
    // mode cannot make one, so it is read as immutable (no writer can be at work there).
    std::error_code ec;
    if (fs::exists(impl->real.string() + "-shm", ec)) throw;
    impl->db.reset();
    impl->db.emplace(
        sqlite::immutable_uri(impl->real),
        sqlite::Options{SQLITE_OPEN_READONLY | SQLITE_OPEN_URI | SQLITE_OPEN_NOMUTEX, options.busy_timeout_ms, true},
        sqlite::classify(impl->ps(), "cannot open the memory"));
    impl->check_meta(map_hash);
  }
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
  // An image of that name is trusted only when it holds these bytes (a changed file is rewritten).
  bool new_file = m.folder.kind(o.image) != ImageFolder::Kind::regular;
  if (!new_file) {
    try {
      new_file = m.folder.read(o.image, kMaxImageBytes, "missing") != bytes;
    } catch (const IoError&) {
      new_file = true;
    }
  }
  if (new_file)
    m.folder.write(".tmp-" + o.image + "-" + std::to_string(::getpid()), o.image, bytes, m.options.sync_images);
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
    if (new_file && !m.referenced(o.image)) m.folder.remove(o.image);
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
  impl_->check_image_name(o);
  return impl_->images / o.image;
}

render::Image ImageMemory::load_image(const Observation& o) const {
  impl_->check_image_name(o);
  const fs::path file = impl_->images / o.image;
  const std::string missing = "the image of record " + std::to_string(o.id) + " is missing";
  std::vector<std::uint8_t> bytes;
  try {
    bytes = impl_->open_folder_for_reading().read(o.image, kMaxImageBytes, missing);
  } catch (const IoError& e) {
    std::error_code ec;
    if (e.path() == impl_->images.string() && !fs::exists(fs::symlink_status(impl_->images, ec)))
      throw IoError(file.string(), missing);
    throw;
  }
  detail::Sha256 sha;
  sha.update(bytes);
  const std::string hash = sha.hex();
  if (hash + ".png" != o.image)
    throw FormatError(file.string(), "content",
                      "the image of record " + std::to_string(o.id) + " does not match its name (its SHA-256 is " +
                          hash + "): the file was changed");
  return render::decode_png(bytes, file.string());
}

fs::path ImageMemory::m3d_path() const {
  return fs::path(impl_->real.string() + ".m3d.bt");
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
