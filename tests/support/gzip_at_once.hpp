#pragma once
// A whole text gzip-compressed in one deflate call, with the state file's settings (level 1, gzip wrapper with
// a fixed header, 32 KiB window, memLevel 8): what a streamed save must equal, and compressed test inputs.
#include <boost/test/unit_test.hpp>
#include <zlib.h>

#include <string>

namespace ricochet::test {

inline std::string gzipAtOnce(const std::string& text) {
    z_stream z{};
    deflateInit2(&z, 1, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
    std::string out(deflateBound(&z, uLong(text.size())) + 64, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
    z.avail_in = uInt(text.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = uInt(out.size());
    BOOST_REQUIRE(deflate(&z, Z_FINISH) == Z_STREAM_END);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

}  // namespace ricochet::test
