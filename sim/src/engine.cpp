// Engine<Ballistic>: straight flights between events.
#include "engine_impl.hpp"

namespace gran::sim {
template class Engine<Ballistic>;
}  // namespace gran::sim
