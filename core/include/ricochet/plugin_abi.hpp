#pragma once
// The entry point of a plugin library: what `ricochet --load-plugin LIB.so` looks for, and the macros that
// write it. A library exports two C functions:
//
//     int  ricochet_plugin_abi_version();                        // the ABI it was compiled against
//     void ricochet_plugin_register(ricochet::PluginRegistrar&); // adds its plugins to the registries
//
// The loader calls the first, refuses the library if the number differs from its own, and only then calls
// the second. Registration therefore never runs code compiled against other headers. (Built-in plugins
// register themselves at start-up instead, with RICOCHET_REGISTER_PLUGIN: they are always this version.)
#include "ricochet/registry.hpp"

#include <memory>
#include <string>
#include <vector>

/// Bumped whenever a public header changes in a way that breaks compiled plugins (a class layout, a virtual
/// function, a signature, or what an element's text holds). Plugins built against another number are refused,
/// not run. What each number changed: CHANGELOG.md, "Plugin ABI".
#define RICOCHET_PLUGIN_ABI_VERSION 14

namespace ricochet {

class System;

/// Handed to a library's registration function: adds plugins to the same registries the built-ins use,
/// marked as coming from that library (so `ricochet plugins` and saved states can name it).
class PluginRegistrar {
public:
    explicit PluginRegistrar(std::string library) : library_(std::move(library)) {}

    /// Registers `Class` (with `static const PluginSchema& describe()` and a constructor taking
    /// (const Config&, System&) or (const Config&, const System&)) as a plugin of kind `Kind`.
    template <class Kind, class Class>
    void add() {
        Registry<Kind>::instance().add(
            Class::describe(),
            [](const Config& config, System& system) { return std::unique_ptr<Kind>(new Class(config, system)); },
            library_);
        types_.push_back(Class::describe().type());
    }

    const std::string& library() const { return library_; }
    /// Types registered so far, in order.
    const std::vector<std::string>& types() const { return types_; }

private:
    std::string library_;
    std::vector<std::string> types_;
};

}  // namespace ricochet

#define RICOCHET_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

/// Opens the registration function of a library that holds several plugins:
///     RICOCHET_PLUGIN_LIBRARY(registrar) {
///         registrar.add<ricochet::Output, FirstOutput>();
///         registrar.add<ricochet::Output, SecondOutput>();
///     }
/// Write it once per library, in one of its source files.
#define RICOCHET_PLUGIN_LIBRARY(registrar)                                                           \
    RICOCHET_PLUGIN_EXPORT int ricochet_plugin_abi_version() { return RICOCHET_PLUGIN_ABI_VERSION; } \
    RICOCHET_PLUGIN_EXPORT void ricochet_plugin_register(::ricochet::PluginRegistrar& registrar)

/// The one line a single-plugin library needs: RICOCHET_EXTERNAL_PLUGIN(Output, PairSeparation)
#define RICOCHET_EXTERNAL_PLUGIN(Kind, Class) \
    RICOCHET_PLUGIN_LIBRARY(registrar) { registrar.add<::ricochet::Kind, Class>(); }
