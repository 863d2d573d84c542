// The 64x64 configurations of the chip, with 8-, 10- and 12-bit ADCs.
#include "hfgrid/rtl/chip.h"

namespace hfgrid::rtl {

template class Chip<64, 64, 8>;
template class Chip<64, 64, 10>;
template class Chip<64, 64, 12>;

}  // namespace hfgrid::rtl
