// The page in a real browser: headless Chromium, driven through chromedriver (WebDriver over
// loopback), loads the page, asks "Is there anyone in the robotics lab?", waits for the answer
// image, the verdict line and the evidence strip (every image with its boxes, the decisive one
// marked) and keeps screenshots (desktop and phone width) in the build folder as artefacts:
// serve-browser.png, serve-browser-phone.png; no image before the first answer, an event list
// without the robot's movement, and a second browser profile that sees none of the first one's
// questions (the privacy policy). The robot is the scripted one (answers in
// milliseconds); QAVIEW_BROWSER_SIM=1 drives the simulated robot with its detector on the example
// building instead, for "Is there food in the kitchen?" (a whole run, looking until sure: a
// minute or more). Without chromium and chromedriver (Debian `chromium`,
// `chromium-driver`) every case exits with 77, which ctest reports as skipped, with the reason.
#include <catch2/catch.hpp>

#include "catch_run.hpp"

#include <netinet/in.h>
#include <sys/socket.h>

#include <cstdlib>
#include <cstring>

#include "example_scene.hpp"
#include "example_world.hpp"
#include "http_client.hpp"
#include "process.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/serve/server.hpp"
#include "qaview/session/session.hpp"
#include "scripted_robot.hpp"

using namespace qaview;
using nlohmann::json;

namespace {

/// `name` on the PATH (or `$env` when set), empty when absent.
std::string find_program(const char* env, const std::string& name) {
  if (const char* e = std::getenv(env); e && *e) return e;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin";
  std::size_t i = 0;
  while (i <= dirs.size()) {
    const std::size_t j = std::min(dirs.find(':', i), dirs.size());
    const auto candidate = std::filesystem::path(dirs.substr(i, j - i)) / name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    i = j + 1;
  }
  return {};
}

std::string chromium() {
  return find_program("QAVIEW_CHROMIUM", "chromium");
}
std::string chromedriver() {
  return find_program("QAVIEW_CHROMEDRIVER", "chromedriver");
}

/// A free loopback port (bound and released: chromedriver takes it right after).
int free_port() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  socklen_t n = sizeof a;
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &n);
  close(s);
  return ntohs(a.sin_port);
}

std::string base64_decode(const std::string& in) {
  std::string out;
  int value = 0, bits = -8;
  for (const unsigned char c : in) {
    const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* at = std::strchr(table, c);
    if (!at || c == 0) continue;  // padding and line breaks
    value = (value << 6) + static_cast<int>(at - table);
    bits += 6;
    if (bits >= 0) {
      out.push_back(static_cast<char>((value >> bits) & 0xff));
      bits -= 8;
    }
  }
  return out;
}

/// One WebDriver session of headless Chromium through chromedriver.
class Browser {
public:
  Browser()
      : driver_({chromedriver(), "--port=" + std::to_string(port_ = free_port()), "--allowed-ips=127.0.0.1"}),
        http_(test::loopback_client(port_, 60)) {
    for (int i = 0; i < 200; ++i) {  // up to 20 s for chromedriver to listen
      if (auto r = http_.Get("/status"); r && r->status == 200) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    const json caps = {
        {"capabilities",
         {{"alwaysMatch",
           {{"browserName", "chrome"},
            {"goog:chromeOptions",
             {{"binary", chromium()},
              {"args",
               {"--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1280,1100",
                "--user-data-dir=" + (profile_.path() / "profile").string()}}}}}}}}};
    const auto session = call("POST", "/session", caps);
    id_ = session["sessionId"].get<std::string>();
  }
  ~Browser() {
    if (!id_.empty()) http_.Delete(("/session/" + id_).c_str());
    driver_.stop(std::chrono::seconds(10));
  }

  /// A WebDriver command; its `value`. Fails the test on an error.
  json call(const std::string& method, const std::string& path, const json& body = json::object()) {
    const std::string full = path.rfind("/session", 0) == 0 && !id_.empty() ? "/session/" + id_ + path.substr(8) : path;
    const auto r = method == "GET"      ? http_.Get(full.c_str())
                   : method == "DELETE" ? http_.Delete(full.c_str())
                                        : http_.Post(full.c_str(), body.dump(), "application/json");
    REQUIRE(r);
    const auto j = json::parse(r->body, nullptr, false);
    INFO(method << " " << full << ": " << r->status << " " << r->body.substr(0, 500));
    REQUIRE(r->status == 200);
    REQUIRE_FALSE(j.is_discarded());
    if (path == "/session") return j["value"];
    return j["value"];
  }
  json run(const std::string& script) {
    return call("POST", "/session/execute/sync", {{"script", script}, {"args", json::array()}});
  }
  std::string element(const std::string& css) {
    const auto e = call("POST", "/session/element", {{"using", "css selector"}, {"value", css}});
    return e.begin().value().get<std::string>();
  }
  /// Runs `script` every 100 ms until it returns true or `timeout_s` passed.
  bool wait_for(const std::string& script, double timeout_s) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < deadline) {
      if (run(script) == true) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }
  void screenshot(const std::filesystem::path& file) {
    write_text_file(file, base64_decode(call("GET", "/session/screenshot").get<std::string>()));
  }

private:
  test::TempDir profile_;
  int port_ = 0;
  test::ChildProcess driver_;
  httplib::Client http_;
  std::string id_;
};

constexpr const char* kImageShown =
    "const i = document.getElementById('answer-image');"
    "return !i.hidden && i.complete && i.naturalWidth > 0;";

/// The answer's verdict line is shown (a robot with a detector; "cannot tell" has no image).
constexpr const char* kVerdictShown = "return !document.getElementById('answer-line').hidden;";

/// Every thumbnail of the evidence strip has loaded.
constexpr const char* kStripLoaded =
    "const s = [...document.querySelectorAll('#evidence-strip img')];"
    "return s.length > 0 && s.every(i => i.complete && i.naturalWidth > 0);";

std::string text_of(Browser& browser, const std::string& id) {
  return browser.run("return document.getElementById('" + id + "').textContent;").get<std::string>();
}

}  // namespace

TEST_CASE("a person asks in the page and the answer image, the verdict and the evidence arrive", "[serve][browser]") {
  const bool sim = std::getenv("QAVIEW_BROWSER_SIM") && std::string(std::getenv("QAVIEW_BROWSER_SIM")) == "1";
  test::ScriptedRobot scripted;
  scripted.step = std::chrono::milliseconds(150);  // slow enough to see it drive
  scripted.image_width = 320;
  scripted.image_height = 240;
  scripted.look = true;  // a robot with a detector: yes, two evidence images, the second decisive
  scripted.moves = 60;   // the robot's movement: on the map, not in the event list
  std::optional<session::Session> session;
  serve::ServerOptions o;
  o.port = 0;
  o.web_dir = std::filesystem::path(QAVIEW_SOURCE_DIR) / "web";
  std::unique_ptr<serve::Server> server;
  if (sim) {
    session::SimulatedSources in;
    in.scene.world = test::example_world_dir() / "world.yaml";
    session.emplace(session::Session::simulated(in));
    server = std::make_unique<serve::Server>(session->scene(), session->ask_function(),
                                             session->robot().navigator.pose(), o);
  } else {
    server =
        std::make_unique<serve::Server>(test::example_scene(), std::ref(scripted), execution::Pose2D{20, 2, 1.5}, o);
  }
  const int port = server->start();
  Browser browser;
  browser.call("POST", "/session/url", {{"url", "http://127.0.0.1:" + std::to_string(port) + "/"}});
  REQUIRE(browser.wait_for("return document.readyState === 'complete';", 20));
  CHECK(browser.run("return document.title;") == "qaview: ask the robot");
  // Before any answer the answer panel shows no image (no broken-image placeholder).
  CHECK(browser.run("const i = document.getElementById('answer-image');"
                    "return getComputedStyle(i).display === 'none' && i.getBoundingClientRect().height === 0;") ==
        true);
  const auto field = browser.element("#question");
  const std::string question = sim ? "Is there food in the kitchen?" : "Is there anyone in the robotics lab?";
  browser.call("POST", "/session/element/" + field + "/value", {{"text", question}});
  browser.call("POST", "/session/element/" + browser.element("#submit") + "/click");
  REQUIRE(browser.wait_for(kVerdictShown, sim ? 600 : 30));
  // The verdict line, P(present) and the reason above the image; the strip below it.
  const std::string line = text_of(browser, "answer-line");
  const bool decided = line.rfind("Yes:", 0) == 0 || line.rfind("No:", 0) == 0;
  CHECK((decided || line.rfind("Cannot tell", 0) == 0));
  const std::string detail = text_of(browser, "answer-detail");
  CHECK(detail.find("P(present) = ") != std::string::npos);
  REQUIRE(browser.wait_for(kStripLoaded, 20));
  const int shown = browser.run("return document.querySelectorAll('#evidence-strip li').length;").get<int>();
  CHECK(shown >= 1);
  // The decisive image is badged and is the answer image (cannot tell has neither).
  CHECK(browser.run("return document.querySelectorAll('#evidence-strip li.decisive .badge').length;") ==
        (decided ? 1 : 0));
  if (decided) {
    REQUIRE(browser.wait_for(kImageShown, 10));
    // The caption says when and from where; the list shows the question answered.
    const std::string caption = text_of(browser, "answer-caption");
    CHECK(caption.find(sim ? "kitchen" : "robotics lab") != std::string::npos);
    CHECK(caption.find("viewpoint") != std::string::npos);
    CHECK(browser.wait_for("return document.querySelector('#questions .status.answered') !== null;", 10));
  }
  if (!sim) {
    CHECK(line == "Yes: person seen in robotics_lab (image 2 of 2)");
    CHECK(detail == "P(present) = 1.000 · person detected in the location (image 2 of 2)");
    CHECK(shown == 2);
    CHECK(browser.run("return document.querySelectorAll('#evidence-strip li')[1].classList.contains('decisive');") ==
          true);
    const std::string caption1 =
        browser.run("return document.querySelectorAll('#evidence-strip .evidence-caption')[1].textContent;");
    CHECK(caption1 == "2: viewpoint 7, t = 4.5 s, 70 % of the field, person 0.90");
    // The answer image is the decisive picture with its box; a click on a thumbnail shows that one.
    const std::string decisive = "return document.getElementById('answer-image').src.endsWith('/evidence/1.png');";
    CHECK(browser.run(decisive) == true);
    browser.run("document.querySelector('#evidence-strip li button').click();");
    CHECK(browser.run("return document.getElementById('answer-image').src.endsWith('/evidence/0.png');") == true);
    browser.run("document.querySelectorAll('#evidence-strip li button')[1].click();");
    CHECK(browser.wait_for(decisive, 5));
    CHECK(browser.wait_for(kImageShown, 10));
    // The event list: what a person follows; no movement, no depth frames.
    const json kinds = browser.run("return [...document.querySelectorAll('#events li')].map(l => l.dataset.kind);");
    CHECK(kinds == json({"started", "goal_sent", "arrived", "image_captured", "finished"}));
    // Another browser profile (its own cookies) sees none of it, on the page or from the API;
    // this one still has its question after a reload.
    Browser second;
    second.call("POST", "/session/url", {{"url", "http://127.0.0.1:" + std::to_string(port) + "/"}});
    REQUIRE(second.wait_for("return document.readyState === 'complete';", 20));
    second.run("refreshList().then(() => { window.listed = document.querySelectorAll('#questions li').length; });");
    CHECK(second.wait_for("return window.listed === 0;", 5));
    CHECK(second.run("return document.body.textContent.includes('robotics lab');") == false);
    second.run("fetch('/api/questions').then(r => r.json()).then(j => { window.seen = j.questions.length; });");
    CHECK(second.wait_for("return window.seen === 0;", 5));
    CHECK(browser.wait_for("return document.querySelectorAll('#questions li').length === 1;", 10));
  }
  // Everything the page loaded came from the server itself (no CDN).
  CHECK(browser.run(
            "return performance.getEntriesByType('resource').every(e => e.name.startsWith(location.origin));") == true);
  browser.run("window.scrollTo(0, 0);");
  browser.screenshot(std::filesystem::path(QAVIEW_BINARY_DIR) / "serve-browser.png");
  // A phone's width: one column, nothing wider than the screen.
  browser.call("POST", "/session/window/rect", {{"width", 390}, {"height", 844}});
  CHECK(browser.wait_for("return document.documentElement.scrollWidth <= window.innerWidth;", 5));
  browser.screenshot(std::filesystem::path(QAVIEW_BINARY_DIR) / "serve-browser-phone.png");
  CHECK(std::filesystem::file_size(std::filesystem::path(QAVIEW_BINARY_DIR) / "serve-browser.png") > 1000);
  WARN("screenshots: " << QAVIEW_BINARY_DIR << "/serve-browser.png, serve-browser-phone.png");
}

int main(int argc, char** argv) {
  bool listing = false;
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--list", 6) == 0) listing = true;
  if (!listing && (chromium().empty() || chromedriver().empty())) {
    std::fprintf(stderr,
                 "SKIPPED: the browser test needs chromium and chromedriver (Debian: apt-get install chromium "
                 "chromium-driver; or set QAVIEW_CHROMIUM / QAVIEW_CHROMEDRIVER)%s%s\n",
                 chromium().empty() ? "; chromium is missing" : "",
                 chromedriver().empty() ? "; chromedriver is missing" : "");
    return 77;
  }
  return qaview::test::run_catch(argc, argv);
}
