#include "flat_json.hpp"

#include "ricochet/errors.hpp"
#include "ricochet/text_util.hpp"

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

namespace ricochet::sweep {

const double* FlatJson::number(const std::string& name) const {
    for (const auto& [k, v] : numbers)
        if (k == name) return &v;
    return nullptr;
}

const std::string* FlatJson::text(const std::string& name) const {
    for (const auto& [k, v] : texts)
        if (k == name) return &v;
    return nullptr;
}

FlatJson readFlatJson(const std::string& path) {
    boost::property_tree::ptree tree;
    try {
        std::ifstream in(path);
        if (!in) throw InputError(path + ": cannot open");
        boost::property_tree::read_json(in, tree);
    } catch (const boost::property_tree::json_parser_error& e) {
        throw InputError(path + ": malformed JSON at line " + std::to_string(e.line()) + ": " + e.message());
    }
    FlatJson out;
    for (const auto& [key, value] : tree) {
        if (!value.empty()) continue;  // arrays
        const std::string& data = value.data();
        if (data == "null") {
            out.numbers.emplace_back(key, NAN);
            continue;
        }
        // The property tree keeps every JSON value as text: a value that reads fully as a number is one.
        try {
            out.numbers.emplace_back(key, parseDouble(data, key));
        } catch (const InputError&) {
            out.texts.emplace_back(key, data);
        }
    }
    return out;
}

namespace {

std::string quoted(const std::string& text) {
    std::string out = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\') out += '\\';
        if (c == '\n') {
            out += "\\n";
            continue;
        }
        out += c;
    }
    return out + "\"";
}

}  // namespace

std::string toJson(const FlatJson& json) {
    std::ostringstream out;
    out << "{";
    const char* sep = "\n  ";
    for (const auto& [k, v] : json.texts) {
        out << sep << quoted(k) << ": " << quoted(v);
        sep = ",\n  ";
    }
    for (const auto& [k, v] : json.numbers) {
        out << sep << quoted(k) << ": " << (std::isfinite(v) ? formatDouble(v) : "null");
        sep = ",\n  ";
    }
    out << "\n}\n";
    return out.str();
}

}  // namespace ricochet::sweep
