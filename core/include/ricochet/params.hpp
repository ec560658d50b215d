#pragma once
// One description of each plugin parameter (type, unit, range, default, text). It serves the loader's
// validation, the saver, `ricochet plugins`, the schema and the docs.
#include <boost/property_tree/ptree.hpp>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace ricochet {

using boost::property_tree::ptree;

enum class ParamType { Real, Integer, Boolean, Text };
const char* toString(ParamType type);

struct ParamSpec {
    std::string name;
    ParamType type = ParamType::Real;
    std::string defaultValue;  ///< empty: required
    std::string unit;
    std::string doc;
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool required() const { return defaultValue.empty(); }
};

/// What a plugin is and what it takes: its XML type name, one line of documentation and its parameters.
class PluginSchema {
public:
    PluginSchema(std::string kind, std::string type, std::string doc);
    PluginSchema& real(std::string name, std::string defaultValue, std::string unit, std::string doc,
                       double min = -std::numeric_limits<double>::infinity(),
                       double max = std::numeric_limits<double>::infinity());
    PluginSchema& integer(std::string name, std::string defaultValue, std::string doc, double min = 0,
                          double max = 9.0e18);
    PluginSchema& boolean(std::string name, std::string defaultValue, std::string doc);
    PluginSchema& text(std::string name, std::string defaultValue, std::string doc);
    /// Attributes the plugin saves as its own state (not user parameters), accepted on load.
    PluginSchema& state(std::string name, std::string doc);

    const std::string& kind() const { return kind_; }
    const std::string& type() const { return type_; }
    const std::string& doc() const { return doc_; }
    const std::vector<ParamSpec>& params() const { return params_; }
    const std::vector<ParamSpec>& stateAttributes() const { return state_; }
    const ParamSpec* find(const std::string& name) const;

private:
    std::string kind_, type_, doc_;
    std::vector<ParamSpec> params_;
    std::vector<ParamSpec> state_;
};

/// A plugin's XML element, read through its schema. Every value is validated: a message names the file,
/// the element and the value at fault. Unknown attributes are refused (they are usually typos).
class Config {
public:
    Config(const ptree& element, const PluginSchema& schema, std::string where);

    double real(const std::string& name) const;
    long long integer(const std::string& name) const;
    bool boolean(const std::string& name) const;
    std::string text(const std::string& name) const;
    bool has(const std::string& name) const;
    /// Raw access to state attributes and children the plugin saved itself.
    const ptree& element() const { return element_; }
    const std::string& where() const { return where_; }
    [[noreturn]] void fail(const std::string& name, const std::string& message) const;

private:
    std::string raw(const std::string& name) const;
    const ParamSpec& spec(const std::string& name) const;

    const ptree& element_;
    const PluginSchema& schema_;
    std::string where_;
};

/// Writes attributes in a stable order with round-trip doubles.
class ConfigWriter {
public:
    explicit ConfigWriter(ptree& element) : element_(element) {}
    ConfigWriter& set(const std::string& name, double value);
    ConfigWriter& set(const std::string& name, long long value);
    ConfigWriter& set(const std::string& name, bool value);
    ConfigWriter& set(const std::string& name, const std::string& value);
    ConfigWriter& set(const std::string& name, const char* value) { return set(name, std::string(value)); }
    ptree& element() { return element_; }

private:
    ptree& element_;
};

}  // namespace ricochet
