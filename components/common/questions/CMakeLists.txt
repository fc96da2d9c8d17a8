# Ground floor: a question as a program (EXIST, COUNT, SPATIAL_YESNO, SPATIAL_WHAT).
mqa_cc_library(NAME mqa_question_program SRCS program.cc HDRS program.h)
