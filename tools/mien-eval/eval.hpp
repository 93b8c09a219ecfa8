#pragma once

int eval_landmarks(int argc, char** argv);
