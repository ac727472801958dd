#include "atlas_folder_json.h"

#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>

namespace rectatlas::cli {
namespace {

using nlohmann::json;

// Typed access to atlas.json's values; every failure is an InputError naming the file, where
// the value sits ("chart 3", "\"borders\" of chart 2, run 5") and what is wrong with it.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(file_, 0, where, what);
  }

  const json& member(const json& object, const char* key, const std::string& where) const {
    const auto it = object.find(key);
    if (it == object.end()) fail(where, fmt::format("\"{}\" is missing", key));
    return *it;
  }
  const json& object(const json& object, const char* key, const std::string& where) const {
    const json& v = member(object, key, where);
    if (!v.is_object()) fail(where, wrong(key, v, "an object"));
    return v;
  }
  const json& array(const json& object, const char* key, const std::string& where) const {
    const json& v = member(object, key, where);
    if (!v.is_array()) fail(where, wrong(key, v, "an array"));
    return v;
  }
  std::int64_t integer(const json& object, const char* key, const std::string& where,
                       std::int64_t lowest = std::numeric_limits<std::int64_t>::min()) const {
    const json& v = member(object, key, where);
    if (!v.is_number_integer()) fail(where, wrong(key, v, "an integer"));
    // Unsigned values beyond the int64 range read as negative through get<std::int64_t>().
    if (v.is_number_unsigned() &&
        v.get<std::uint64_t>() >
            static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      fail(where, fmt::format("\"{}\" is {}, out of range", key, v.dump()));
    const auto x = v.get<std::int64_t>();
    if (x < lowest) fail(where, fmt::format("\"{}\" is {}, below {}", key, x, lowest));
    return x;
  }
  //! An index into something of `count` elements.
  std::size_t index(const json& object, const char* key, const std::string& where,
                    std::size_t count, const char* what) const {
    const std::int64_t x = integer(object, key, where, 0);
    if (static_cast<std::uint64_t>(x) >= count)
      fail(where, fmt::format("\"{}\" is {}, but there are {} {}", key, x, count, what));
    return static_cast<std::size_t>(x);
  }
  //! An index as index(), or kInvalidIndex for null.
  Index optional_index(const json& object, const char* key, const std::string& where,
                       std::size_t count, const char* what) const {
    if (member(object, key, where).is_null()) return kInvalidIndex;
    return static_cast<Index>(index(object, key, where, count, what));
  }
  double number(const json& object, const char* key, const std::string& where) const {
    const json& v = member(object, key, where);
    if (!v.is_number()) fail(where, wrong(key, v, "a number"));
    return v.get<double>();
  }
  bool boolean(const json& object, const char* key, const std::string& where) const {
    const json& v = member(object, key, where);
    if (!v.is_boolean()) fail(where, wrong(key, v, "true or false"));
    return v.get<bool>();
  }
  chart::Side side(const json& object, const char* key, const std::string& where) const {
    const json& v = member(object, key, where);
    static constexpr std::array<chart::Side, 4> kSides = {chart::Side::kBottom, chart::Side::kRight,
                                                          chart::Side::kTop, chart::Side::kLeft};
    if (v.is_string())
      for (const chart::Side s : kSides)
        if (v.get<std::string>() == chart::side_name(s)) return s;
    fail(where, wrong(key, v, "\"bottom\", \"right\", \"top\" or \"left\""));
  }
  //! Each element of an array, which must be an object, with its position.
  template <class Fn>
  void each_object(const json& list, const std::string& where, const char* element, Fn&& fn) const {
    for (std::size_t i = 0; i < list.size(); ++i) {
      std::string at = where;
      if (!at.empty()) at += ", ";
      at += fmt::format("{} {}", element, i);
      if (!list[i].is_object()) fail(at, fmt::format("is {}, not an object", shown(list[i])));
      fn(list[i], i, at);
    }
  }

 private:
  // A short value as written, anything longer by its type.
  static std::string shown(const json& v) {
    if (v.is_structured()) return v.is_array() ? "an array" : "an object";
    std::string s = v.dump();
    return s.size() <= 40 ? s : std::string(v.type_name());
  }
  static std::string wrong(const char* key, const json& v, const char* wanted) {
    return fmt::format("\"{}\" is {}, not {}", key, shown(v), wanted);
  }

  std::string file_;
};

JsonChart read_chart(const Reader& r, const json& c, const std::string& where, std::size_t id,
                     std::size_t textures) {
  if (r.integer(c, "id", where) != static_cast<std::int64_t>(id))
    r.fail(where, fmt::format("\"id\" is {}, not its position {}", c["id"].dump(), id));
  JsonChart out;
  out.placement.x = r.integer(c, "x", where, 0);
  out.placement.y = r.integer(c, "y", where, 0);
  out.placement.rotated = r.boolean(c, "rotated", where);
  out.placement.texture = r.index(c, "texture", where, textures, "textures");
  out.width = r.integer(c, "w", where, 1);
  out.height = r.integer(c, "h", where, 1);
  out.faces = static_cast<std::size_t>(r.integer(c, "faces", where, 1));
  return out;
}

chart::BorderRun read_run(const Reader& r, const json& j, const std::string& where,
                          std::size_t charts, std::size_t segments) {
  chart::BorderRun run;
  run.side = r.side(j, "side", where);
  run.begin = r.integer(j, "begin", where, 0);
  run.texels = r.integer(j, "texels", where, 1);
  run.segment = static_cast<Index>(r.index(j, "segment", where, segments, "segments"));
  run.neighbour = r.optional_index(j, "neighbour", where, charts, "charts");
  if (run.neighbour == kInvalidIndex) return run;
  run.neighbour_side = r.side(j, "neighbour_side", where);
  run.neighbour_begin = r.integer(j, "neighbour_begin", where, 0);
  run.reversed = r.boolean(j, "reversed", where);
  return run;
}

}  // namespace

AtlasJson parse_atlas_json(const std::string& text, const std::string& file, json& raw) {
  const Reader r(file);
  try {
    raw = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.what() reads "[json.exception.parse_error.101] parse error at line 3, column 5: ...".
    const std::string what = e.what();
    const std::size_t at = what.find("] ");
    r.fail("", "not JSON: " + (at == std::string::npos ? what : what.substr(at + 2)));
  }
  if (!raw.is_object()) r.fail("", "not a JSON object");
  const json& format = r.member(raw, "format", "");
  if (format != "rectatlas-atlas")
    r.fail("", fmt::format("\"format\" is {}, not \"rectatlas-atlas\" (not written by 'rectatlas "
                           "atlas')",
                           format.dump()));
  const json& version = r.member(raw, "version", "");
  if (version != 1)
    r.fail("", fmt::format("\"version\" is {}; this rectatlas reads version 1", version.dump()));

  AtlasJson out;
  out.width = r.integer(raw, "width", "", 1);
  out.height = r.integer(raw, "height", "", 1);
  out.gamma = r.number(raw, "gamma", "");
  if (!(out.gamma > 0.0) || !std::isfinite(out.gamma))
    r.fail("", fmt::format("\"gamma\" is {}, not a positive number", out.gamma));

  r.each_object(
      r.array(raw, "textures", ""), "", "texture",
      [&](const json& t, std::size_t, const std::string& where) {
        out.textures.push_back({r.integer(t, "width", where, 1), r.integer(t, "height", where, 1)});
      });
  if (out.textures.empty()) r.fail("", "\"textures\" is empty");
  r.each_object(r.array(raw, "charts", ""), "", "chart",
                [&](const json& c, std::size_t k, const std::string& where) {
                  out.charts.push_back(read_chart(r, c, where, k, out.textures.size()));
                });
  const std::size_t n = out.charts.size();
  if (n == 0) r.fail("", "\"charts\" is empty");
  r.each_object(r.array(raw, "segments", ""), "", "segment",
                [&](const json& s, std::size_t, const std::string& where) {
                  JsonSegment sg;
                  sg.chart = static_cast<Index>(r.index(s, "chart", where, n, "charts"));
                  sg.other_chart = r.optional_index(s, "other_chart", where, n, "charts");
                  sg.texels = r.integer(s, "texels", where, 1);
                  sg.edges = static_cast<std::size_t>(r.integer(s, "edges", where, 1));
                  out.segments.push_back(sg);
                });

  const json& borders = r.array(raw, "borders", "");
  if (borders.size() != n)
    r.fail("", fmt::format("\"borders\" has {} lists of runs for {} charts", borders.size(), n));
  out.borders.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::string where = fmt::format("\"borders\" of chart {}", k);
    if (!borders[k].is_array()) r.fail(where, "is not an array of runs");
    r.each_object(borders[k], where, "run", [&](const json& j, std::size_t, const std::string& at) {
      out.borders[k].push_back(read_run(r, j, at, n, out.segments.size()));
    });
  }

  if (const auto input = raw.find("input");
      input != raw.end() && input->is_object() && input->contains("vertices"))
    out.input_vertices = static_cast<std::size_t>(r.integer(*input, "vertices", "\"input\"", 0));
  if (const auto s = raw.find("seconds");
      s != raw.end() && s->is_object() && s->contains("pack") && (*s)["pack"].is_number())
    out.pack_seconds = (*s)["pack"].get<double>();
  return out;
}

std::string describe_run(const chart::BorderRun& run) {
  std::string s = fmt::format("{} {}..{} (segment {})", chart::side_name(run.side), run.begin,
                              run.begin + run.texels, run.segment);
  if (run.neighbour == kInvalidIndex) return s + " on the mesh boundary";
  return s + fmt::format(" against chart {} {} {}..{}{}", run.neighbour,
                         chart::side_name(run.neighbour_side), run.neighbour_begin,
                         run.neighbour_begin + run.texels, run.reversed ? " reversed" : "");
}

}  // namespace rectatlas::cli
