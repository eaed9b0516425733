#pragma once
// The vistask_tabletop_pcd tool as a function (vistask_tabletop_pcd.cpp), so that a test can
// run it in a forked child without loading the program again for each input.

//! Runs the tool on a command line; returns its exit status (0, 1 bad input, 2 bad option).
//! Never throws: every error is one line on stderr.
int vistask_tabletop_pcd(int argc, char** argv);
