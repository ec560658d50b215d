#pragma once
// One registry per plugin kind. A plugin registers itself with one line in its own source file:
//     RICOCHET_REGISTER_PLUGIN(Interaction, HardSphere)
// Plugins are compiled into an object library (not a static archive), so the registration is never dropped.
#include "ricochet/errors.hpp"
#include "ricochet/params.hpp"
#include "ricochet/text_util.hpp"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace ricochet {

class System;

template <class Kind>
class Registry {
public:
    using Factory = std::function<std::unique_ptr<Kind>(const Config&, System&)>;
    struct Entry {
        const PluginSchema* schema;
        Factory make;
        std::string origin;  ///< "built-in" or the library it was loaded from
    };

    static Registry& instance() {
        static Registry registry;
        return registry;
    }

    bool add(const PluginSchema& schema, Factory make, std::string origin = "built-in") {
        auto [it, inserted] = entries_.emplace(schema.type(), Entry{&schema, std::move(make), origin});
        if (!inserted)
            throw InputError("plugin type '" + schema.type() + "' (" + schema.kind() + ") registered twice: by " +
                             it->second.origin + " and by " + origin);
        return true;
    }

    const Entry* find(const std::string& type) const {
        auto it = entries_.find(type);
        return it == entries_.end() ? nullptr : &it->second;
    }

    /// Looks the type up or fails with the list of known types and the nearest one.
    const Entry& get(const std::string& type, const std::string& kind, const std::string& where) const {
        if (const Entry* e = find(type)) return *e;
        std::vector<std::string> known = names();
        std::string message = where + ": unknown " + kind + " type '" + type + "'; known: " + join(known, ", ");
        if (!known.empty()) message += " (did you mean '" + nearest(type, known) + "'?)";
        throw InputError(message);
    }

    std::unique_ptr<Kind> create(const std::string& type, const std::string& kind, const ptree& element,
                                 const std::string& where, System& system) const {
        const Entry& entry = get(type, kind, where);
        Config config(element, *entry.schema, where);
        return entry.make(config, system);
    }

    std::vector<std::string> names() const {
        std::vector<std::string> out;
        for (const auto& [name, entry] : entries_) out.push_back(name);
        return out;
    }
    const std::map<std::string, Entry>& entries() const { return entries_; }

private:
    std::map<std::string, Entry> entries_;
};

/// Registers class `Class` (with `static const PluginSchema& describe()` and a constructor taking
/// (const Config&, System&)) as a plugin of kind `Kind`.
#define RICOCHET_REGISTER_PLUGIN(Kind, Class)                                                           \
    namespace {                                                                                          \
    [[maybe_unused]] const bool registered_##Class = ::ricochet::Registry<::ricochet::Kind>::instance().add( \
        Class::describe(), [](const ::ricochet::Config& c, ::ricochet::System& s) {                      \
            return std::unique_ptr<::ricochet::Kind>(new Class(c, s));                                   \
        });                                                                                              \
    }

}  // namespace ricochet
