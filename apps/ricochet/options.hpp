#pragma once
// Shared command-line parsing: --help text, one-line errors and exit status 2 for bad options.
#include <boost/program_options.hpp>

#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace ricochet::cli {

namespace po = boost::program_options;

/// Parses `args`; returns an exit status if the command should stop (help printed or bad options).
inline std::optional<int> parseOptions(const std::string& command, const std::string& synopsis,
                                       const po::options_description& options,
                                       const po::positional_options_description& positional,
                                       const std::vector<std::string>& args, po::variables_map& vm) {
    try {
        po::store(po::command_line_parser(args).options(options).positional(positional).run(), vm);
        if (vm.count("help")) {
            std::cout << "usage: ricochet " << command << " " << synopsis << "\n\n" << options << "\n";
            return 0;
        }
        po::notify(vm);
    } catch (const po::error& e) {
        std::fprintf(stderr, "ricochet %s: %s (try 'ricochet %s --help')\n", command.c_str(), e.what(), command.c_str());
        return 2;
    }
    return std::nullopt;
}

}  // namespace ricochet::cli
