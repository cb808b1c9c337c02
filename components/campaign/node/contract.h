#pragma once
// The topic contract as a campaign's criteria check it: the registry's topics (topics.h) and their
// types (the core links no DDS, so the executable and the tests hand it this).

#include "campaign/criteria.h"
#include "devre/runtime/topics.h"

namespace devre::campaign {

Contract registry_contract();

}  // namespace devre::campaign
