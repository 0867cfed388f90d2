// Everything in the DBC toolkit.
#pragma once

#include "zeus/dbc/can_frame.hpp"
#include "zeus/dbc/candump.hpp"
#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/integrity.hpp"
#include "zeus/dbc/model.hpp"
#include "zeus/dbc/parser.hpp"
#include "zeus/dbc/result.hpp"
#include "zeus/dbc/text_file.hpp"
#include "zeus/dbc/writer.hpp"
