// vistask_tabletop_pcd: see vistask_tabletop_pcd.cpp.
#include "vistask_tabletop_pcd.hpp"

int main(int argc, char** argv) {
  return vistask_tabletop_pcd(argc, argv);
}
