#include "engine/json_source.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <iterator>
#include <optional>

namespace penumbra {
namespace {

// nlohmann's SAX events carry no positions, but its lexer pulls characters
// one at a time through the input iterator. This iterator reports how far the
// lexer has read, so each event knows where its token ends; the token's start
// is then found by skipping the separators after the previous event.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* at, const char* begin, std::size_t* consumed)
      : at_(at), begin_(begin), consumed_(consumed) {}
  reference operator*() const { return *at_; }
  CountingIterator& operator++() {
    ++at_;
    *consumed_ = std::size_t(at_ - begin_);
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& other) const { return at_ == other.at_; }
  bool operator!=(const CountingIterator& other) const { return at_ != other.at_; }

 private:
  const char* at_;
  const char* begin_;
  std::size_t* consumed_;
};

bool isSeparator(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',' || c == ':' || c == ']' || c == '}';
}

// nlohmann's messages read "[json.exception.parse_error.101] parse error at
// line 3, column 9: syntax error while parsing object - unexpected string
// literal; expected '}'". The context word says what the parser was doing,
// which is what a person needs to hear.
std::string readableSyntaxError(const std::string& what, const std::string& offendingText) {
  const std::string marker = "syntax error while parsing ";
  const std::size_t at = what.find(marker);
  if (at == std::string::npos) {
    const std::size_t colon = what.find(": ");
    return colon == std::string::npos ? what : what.substr(colon + 2);
  }
  const std::size_t contextStart = at + marker.size();
  const std::size_t dash = what.find(" - ", contextStart);
  const std::string context = what.substr(contextStart, dash == std::string::npos ? std::string::npos : dash - contextStart);
  std::string detail = dash == std::string::npos ? std::string() : what.substr(dash + 3);

  std::string found;
  if (detail.rfind("unexpected ", 0) == 0) {
    found = detail.substr(11, detail.find(';') == std::string::npos ? std::string::npos : detail.find(';') - 11);
  } else {
    // A lexer error ("invalid literal; last read: 'tru'"): its own words are the finding.
    const std::size_t lastRead = detail.find("; last read:");
    found = detail.substr(0, lastRead);
    if (!offendingText.empty()) found += fmt::format(" near `{}`", offendingText);
    if (offendingText.rfind('/', 0) == 0) found += " (JSON has no comments)";
  }
  if (found == "end of input") found = "the end of the file";

  std::string expected;
  if (context == "object") expected = "expected ',' or '}' after an object member";
  else if (context == "object key") expected = "expected a member name in double quotes";
  else if (context == "object separator") expected = "expected ':' after the member name";
  else if (context == "array") expected = "expected ',' or ']' after an array element";
  else if (detail.find("; expected end of input") != std::string::npos) expected = "expected the end of the file after the top-level value";
  else expected = "expected a value (object, array, string, number, true, false or null)";

  std::string message = fmt::format("{}, found {}", expected, found);
  if (context == "object key" && found == "'}'") message += " (JSON allows no comma before '}')";
  if (context == "value" && found == "']'") message += " (JSON allows no comma before ']')";
  return message;
}

}  // namespace

std::string jsonPointerToken(std::string_view key) {
  std::string out;
  out.reserve(key.size());
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

// Builds the DOM and the source map from SAX events (the interface
// nlohmann::json_sax describes, used through sax_parse's template).
class JsonSourceBuilder {
 public:
  JsonSourceBuilder(JsonSource& out, const std::string& text, const std::size_t& consumed)
      : out_(out), text_(text), consumed_(consumed) {}

  bool null() { return value(nullptr, TokenEnd::Consumed); }
  bool boolean(bool v) { return value(v, TokenEnd::Consumed); }
  bool number_integer(std::int64_t v) { return value(v, TokenEnd::Number); }
  bool number_unsigned(std::uint64_t v) { return value(v, TokenEnd::Number); }
  bool number_float(double v, const std::string&) { return value(v, TokenEnd::Number); }
  bool string(std::string& v) { return value(std::move(v), TokenEnd::Consumed); }
  bool binary(OrderedJson::binary_t&) { return value(nullptr, TokenEnd::Consumed); }  // never from the JSON lexer

  bool start_object(std::size_t) { return open(OrderedJson::object()); }
  bool start_array(std::size_t) { return open(OrderedJson::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(std::string& name) {
    const std::size_t start = tokenStart(TokenEnd::Consumed);
    Frame& frame = stack_.back();
    const std::string pointer = frame.pointer + "/" + jsonPointerToken(name);
    if (frame.value->contains(name)) {
      const SourceLocation first = out_.atOffset(out_.keyOffsets_.at(pointer));
      error_ = InputError(out_.atOffset(start), fmt::format("duplicate key \"{}\"", name),
                          fmt::format("the same object already has it at line {}, column {}; keep one", first.line,
                                      first.column));
      return false;
    }
    out_.keyOffsets_[pointer] = start;
    frame.key = std::move(name);
    return true;
  }

  bool parse_error(std::size_t position, const std::string& /*lexerToken*/, const nlohmann::detail::exception& ex) {
    const std::size_t start = offendingTokenStart(position);
    // The lexer's token text is only reliable for strings and numbers; for
    // the rest, quote the file itself.
    const std::size_t end = std::min(std::max(position, start + 1), text_.size());
    const std::string token = start < text_.size() ? text_.substr(start, std::min<std::size_t>(end - start, 40)) : "";
    std::string message = ex.id == 406 ? fmt::format("number {} is out of range: it overflows to infinity", token)
                                       : readableSyntaxError(ex.what(), token);
    error_ = InputError(out_.atOffset(start), message);
    return false;
  }

  const std::optional<InputError>& error() const { return error_; }

 private:
  struct Frame {
    OrderedJson* value;
    std::string pointer;
    std::size_t nextIndex = 0;
    std::string key;
  };

  // Where a token ends, for scanning on to the next one. Events fire before
  // the parser asks for the next token, so what the lexer consumed ends the
  // token, except after a number, where it has read one character more.
  enum class TokenEnd { Consumed, Number, OneCharacter };

  std::size_t tokenStart(TokenEnd endKind) {
    std::size_t i = scanFrom_;
    while (i < text_.size() && isSeparator(text_[i])) ++i;
    std::size_t end = i + 1;
    if (endKind == TokenEnd::Consumed) end = std::max(end, consumed_);
    if (endKind == TokenEnd::Number)
      while (end < text_.size() && std::strchr("0123456789+-.eE", text_[end]) != nullptr) ++end;
    scanFrom_ = end;
    return i;
  }

  // The token the parser choked on starts after the last event's token,
  // past whitespace and any separators it accepted (those end before the
  // position the lexer had reached).
  std::size_t offendingTokenStart(std::size_t position) const {
    std::size_t i = scanFrom_;
    while (i < text_.size()) {
      const char c = text_[i];
      const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r';
      const bool acceptedSeparator = std::strchr(",:[]{}", c) != nullptr && i + 1 < position;
      if (!space && !acceptedSeparator) break;
      ++i;
    }
    return i;
  }

  // Places a new value in the innermost container and records where it starts.
  OrderedJson* place(OrderedJson v, std::string& pointer, TokenEnd endKind) {
    const std::size_t start = tokenStart(endKind);
    if (stack_.empty()) {
      pointer.clear();
      out_.valueOffsets_[pointer] = start;
      out_.root_ = std::move(v);
      return &out_.root_;
    }
    Frame& frame = stack_.back();
    OrderedJson* slot;
    if (frame.value->is_array()) {
      pointer = frame.pointer + "/" + std::to_string(frame.nextIndex++);
      frame.value->push_back(std::move(v));
      slot = &frame.value->back();
    } else {
      pointer = frame.pointer + "/" + jsonPointerToken(frame.key);
      slot = &((*frame.value)[frame.key] = std::move(v));
    }
    out_.valueOffsets_[pointer] = start;
    return slot;
  }

  bool value(OrderedJson v, TokenEnd endKind) {
    std::string pointer;
    place(std::move(v), pointer, endKind);
    return true;
  }

  bool open(OrderedJson container) {
    if (stack_.size() >= kMaxJsonNesting) {
      error_ = InputError(out_.atOffset(tokenStart(TokenEnd::OneCharacter)),
                          fmt::format("arrays and objects nested more than {} deep", kMaxJsonNesting),
                          "a scene needs a few levels (groups and CSG trees a few dozen); flatten the file");
      return false;
    }
    std::string pointer;
    OrderedJson* slot = place(std::move(container), pointer, TokenEnd::OneCharacter);
    stack_.push_back(Frame{slot, std::move(pointer), 0, {}});
    return true;
  }

  bool close() {
    stack_.pop_back();
    return true;
  }

  JsonSource& out_;
  const std::string& text_;
  const std::size_t& consumed_;
  std::size_t scanFrom_ = 0;
  std::vector<Frame> stack_;
  std::optional<InputError> error_;
};

JsonSource JsonSource::parse(std::string_view text, std::string fileName) {
  JsonSource source;
  source.fileName_ = std::move(fileName);
  source.text_.assign(text);
  source.lineStarts_.push_back(0);
  for (std::size_t i = 0; i < source.text_.size(); ++i)
    if (source.text_[i] == '\n') source.lineStarts_.push_back(i + 1);

  std::size_t consumed = 0;
  const char* begin = source.text_.data();
  const char* end = begin + source.text_.size();
  JsonSourceBuilder builder(source, source.text_, consumed);
  const bool ok = OrderedJson::sax_parse(CountingIterator(begin, begin, &consumed),
                                         CountingIterator(end, begin, &consumed), &builder);
  if (!ok) {
    if (builder.error()) throw *builder.error();
    throw InputError(source.atOffset(consumed), "the JSON parser stopped here");
  }
  return source;
}

SourceLocation JsonSource::atOffset(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  const auto next = std::upper_bound(lineStarts_.begin(), lineStarts_.end(), offset);
  const std::size_t line = std::size_t(next - lineStarts_.begin());  // 1-based
  const std::size_t lineStart = lineStarts_[line - 1];
  // Columns count characters: UTF-8 continuation bytes do not start one.
  int column = 1;
  for (std::size_t i = lineStart; i < offset; ++i)
    if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;
  return {fileName_, int(line), column};
}

namespace {

/// Whether `pointer` is `prefix` or lies inside it.
bool within(const std::string& pointer, const std::string& prefix) {
  return pointer.size() >= prefix.size() && pointer.compare(0, prefix.size(), prefix) == 0 &&
         (pointer.size() == prefix.size() || pointer[prefix.size()] == '/');
}

/// The reference tokens of a JSON pointer, unescaped ("~1" is '/', "~0" is '~').
std::vector<std::string> pointerTokens(const std::string& pointer) {
  std::vector<std::string> tokens;
  for (std::size_t i = 0; i < pointer.size(); ++i) {
    if (pointer[i] == '/') {
      tokens.emplace_back();
    } else if (pointer[i] == '~' && i + 1 < pointer.size()) {
      tokens.back().push_back(pointer[i + 1] == '1' ? '/' : '~');
      ++i;
    } else {
      tokens.back().push_back(pointer[i]);
    }
  }
  return tokens;
}

}  // namespace

void JsonSource::override(const std::string& pointer, OrderedJson value, const std::string& origin) {
  const SourceLocation where{origin, 0, 0};
  OrderedJson* at = &root_;
  std::string walked;
  for (const std::string& token : pointerTokens(pointer)) {
    if (at->is_null()) *at = OrderedJson::object();
    if (at->is_object()) {
      at = &(*at)[token];
    } else if (at->is_array()) {
      const bool digits = !token.empty() && token.size() < 10 && token.find_first_not_of("0123456789") == std::string::npos;
      if (!digits || std::stoul(token) >= at->size())
        throw InputError(where,
                         fmt::format("\"{}\" is an array of {} entries, and \"{}\" is not one of its indices", walked,
                                     at->size(), token),
                         fmt::format("name an entry by its index from 0, e.g. {}.0", walked));
      at = &(*at)[std::stoul(token)];
    } else {
      throw InputError(where,
                       fmt::format("\"{}\" is {}, not an object, so it has no \"{}\"", walked,
                                   at->is_string() ? "a string" : "a value", token),
                       fmt::format("set {} itself", walked));
    }
    walked = walked.empty() ? token : fmt::format("{}.{}", walked, token);
  }
  *at = std::move(value);
  overrides_.emplace_back(pointer, origin);
}

SourceLocation JsonSource::locate(const std::string& pointer) const {
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it)
    if (within(pointer, it->first)) return {it->second, 0, 0};
  std::string p = pointer;
  while (true) {
    const auto it = valueOffsets_.find(p);
    if (it != valueOffsets_.end()) return atOffset(it->second);
    if (p.empty()) return {fileName_, 0, 0};
    p.erase(p.rfind('/'));
  }
}

SourceLocation JsonSource::locateKey(const std::string& pointer) const {
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it)
    if (within(pointer, it->first)) return {it->second, 0, 0};
  const auto it = keyOffsets_.find(pointer);
  return it != keyOffsets_.end() ? atOffset(it->second) : locate(pointer);
}

}  // namespace penumbra
