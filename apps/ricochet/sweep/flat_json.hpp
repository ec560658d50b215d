#pragma once
// The flat JSON objects of `ricochet run --summary` and of a task's result: name -> number (null: NaN)
// or name -> text. Nested arrays (tensors) are skipped: a sweep tabulates scalars.
#include <string>
#include <utility>
#include <vector>

namespace ricochet::sweep {

struct FlatJson {
    std::vector<std::pair<std::string, double>> numbers;  ///< in file order
    std::vector<std::pair<std::string, std::string>> texts;
    const double* number(const std::string& name) const;
    const std::string* text(const std::string& name) const;
};

/// Throws InputError naming the file if it is missing or malformed.
FlatJson readFlatJson(const std::string& path);
std::string toJson(const FlatJson& json);

}  // namespace ricochet::sweep
