#pragma once
// Everything a plugin needs, in one include (the installed plugin API):
//   plugin.hpp      the plugin kinds; for outputs: Output, its hooks, CollisionRecord, RunInfo
//   system.hpp      the particles, species, box and dynamics an output reads (through a const System&)
//   params.hpp      PluginSchema (declare parameters), Config (read them), ConfigWriter (save them)
//   results.hpp     Results: scalars, vectors, matrices and tables written at the end of a run
//   block_average.hpp  block averages with error estimates
//   row_text.hpp    TextRows, addRows: a plugin's own per-particle rows in a state, read and written in pieces
//   errors.hpp      InputError (bad parameters), RunError (a run that cannot go on)
//   plugin_abi.hpp  the library entry point: RICOCHET_EXTERNAL_PLUGIN(Kind, Class)
#include "ricochet/block_average.hpp"
#include "ricochet/errors.hpp"
#include "ricochet/params.hpp"
#include "ricochet/plugin.hpp"
#include "ricochet/plugin_abi.hpp"
#include "ricochet/results.hpp"
#include "ricochet/row_text.hpp"
#include "ricochet/system.hpp"
#include "ricochet/text_util.hpp"
