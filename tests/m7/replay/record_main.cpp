// m7_record_sitl_flight OUT.nnfcseq: records the SITL flight of record_sitl_flight.h into a file (the
// committed tests/m7/data/sitl_x500_neural_square.nnfcseq is made by it; the release tests check that it
// still equals a fresh recording).
#include <cstdio>
#include <exception>
#include <fstream>

#include "record_sitl_flight.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.nnfcseq\n", argv[0]);
    return 2;
  }
  try {
    const auto rec = nnfc::m7_replay::record_sitl_flight(NNFC_SOURCE_DIR);
    std::ofstream f(argv[1], std::ios::binary);
    f.write(reinterpret_cast<const char*>(rec.bytes.data()), std::streamsize(rec.bytes.size()));
    if (!f) throw std::runtime_error(std::string(argv[1]) + ": cannot write");
    size_t published = 0;
    for (const auto& m : rec.motors) published += m.published;
    std::fprintf(stderr, "%s: %zu bytes, %zu records, %.2f s of flight, %zu motor commands (%u from the neural mode)\n",
                 argv[1], rec.bytes.size(), rec.motors.size(), rec.flight_seconds, published, rec.neural_steps);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "m7_record_sitl_flight: %s\n", e.what());
    return 1;
  }
  return 0;
}
