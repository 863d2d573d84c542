// The 256x256 configurations of the chip, with 8-, 10- and 12-bit ADCs.
#include "hfgrid/rtl/chip.h"

namespace hfgrid::rtl {

template class Chip<256, 256, 8>;
template class Chip<256, 256, 10>;
template class Chip<256, 256, 12>;

}  // namespace hfgrid::rtl
