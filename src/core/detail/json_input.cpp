#include "core/detail/json_input.hpp"

#include "qaview/core/error.hpp"

namespace qaview::detail {
namespace {

using json = nlohmann::json;

/// nlohmann's DOM builder behind a SAX handler that bounds the nesting and the strings as it
/// goes (its parser-callback form rescans a container at every member: quadratic in big arrays).
class BoundedSax {
public:
  BoundedSax(json& root, const std::string& file, const JsonLimits& limits, const Progress& progress)
      : dom_(root, true), file_(file), limits_(limits), progress_(progress) {}

  bool null() { return tick() && dom_.null(); }
  bool boolean(bool v) { return tick() && dom_.boolean(v); }
  bool number_integer(json::number_integer_t v) { return tick() && dom_.number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return tick() && dom_.number_unsigned(v); }
  bool number_float(json::number_float_t v, const json::string_t& s) { return tick() && dom_.number_float(v, s); }
  bool string(json::string_t& v) { return check_string(v, "a string") && dom_.string(v); }
  bool binary(json::binary_t& v) { return tick() && dom_.binary(v); }
  bool key(json::string_t& v) { return check_string(v, "a key") && dom_.key(v); }
  bool start_object(std::size_t n) { return open() && dom_.start_object(n); }
  bool end_object() { return close() && dom_.end_object(); }
  bool start_array(std::size_t n) { return open() && dom_.start_array(n); }
  bool end_array() { return close() && dom_.end_array(); }
  bool parse_error(std::size_t position, const std::string& /*last_token*/, const nlohmann::detail::exception& e) {
    throw FormatError(file_, "byte " + std::to_string(position), std::string("invalid JSON: ") + e.what());
  }

private:
  bool tick() {
    if ((++events_ & 4095U) == 0) progress_.throw_if_cancelled();
    return true;
  }
  bool open() {
    if (++depth_ > limits_.max_depth)
      throw FormatError(file_, "nesting",
                        "arrays and objects nested deeper than " + std::to_string(limits_.max_depth) + " levels");
    return tick();
  }
  bool close() {
    --depth_;
    return true;
  }
  bool check_string(const json::string_t& v, const char* what) {
    if (v.size() > limits_.max_string_bytes)
      throw FormatError(file_, "string",
                        std::string(what) + " of " + std::to_string(v.size()) + " bytes, more than the limit of " +
                            std::to_string(limits_.max_string_bytes));
    return tick();
  }

  nlohmann::detail::json_sax_dom_parser<json> dom_;
  const std::string& file_;
  const JsonLimits& limits_;
  const Progress& progress_;
  int depth_ = 0;
  std::size_t events_ = 0;
};

}  // namespace

json parse_json(std::string_view text, const std::string& file, const JsonLimits& limits, const Progress& progress) {
  json root;
  BoundedSax sax(root, file, limits, progress);
  json::sax_parse(text.begin(), text.end(), &sax);  // a syntax error throws in BoundedSax::parse_error
  return root;
}

}  // namespace qaview::detail
