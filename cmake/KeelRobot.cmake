# keel_add_robot(NAME <name> URDF <file> [SPEC <file>]) — placeholder until the generator lands.
include_guard(GLOBAL)
