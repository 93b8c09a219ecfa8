#pragma once

int eval_landmarks(int argc, char** argv);
int eval_warp(int argc, char** argv);
int eval_ced(int argc, char** argv);
int eval_portrait(int argc, char** argv);
