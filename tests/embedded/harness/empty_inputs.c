/* Input tables when the host program has not written any (the image still builds and runs every
 * kernel zero times). */
#include "mechgen_embedded.h"

const mechgen_embedded_input_table mechgen_embedded_inputs[1] = {{"", "", 0u, 0u, 0}};
const unsigned mechgen_embedded_n_inputs = 0u;
