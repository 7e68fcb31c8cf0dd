// Engine<Accelerated>: parabolic flights for the accelerated heat bath.
#include "engine_impl.hpp"
#include "gran/sim/accelerated_motion.hpp"

namespace gran::sim {
template class Engine<Accelerated>;
}  // namespace gran::sim
