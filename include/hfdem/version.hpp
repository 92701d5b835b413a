// SPDX-License-Identifier: MIT
/// \file Library version.
#pragma once
#define HFDEM_VERSION_MAJOR 0
#define HFDEM_VERSION_MINOR 1
#define HFDEM_VERSION_PATCH 0
#define HFDEM_VERSION_STRING "0.1.0"
