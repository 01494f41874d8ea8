# Runs `skyisle experiment PLAN --budget smoke` into a fresh OUT and checks the
# report: every run evaluated, the tables and plots present. SETTING: the plan's
# setting (paper, rule-blue, mission).
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${SKYISLE}" experiment "${PLAN}" --setting "${SETTING}" --budget smoke --jobs 2 --out "${OUT}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "skyisle experiment exited ${rc}")
endif()
if(NOT EXISTS "${OUT}/REPORT.md")
  message(FATAL_ERROR "no REPORT.md in ${OUT}")
endif()
file(READ "${OUT}/REPORT.md" report)
if(report MATCHES "missing")
  message(FATAL_ERROR "REPORT.md lists runs without evaluation:\n${report}")
endif()
if(NOT report MATCHES "\\| average reward \\|" OR NOT report MATCHES "!\\[")
  message(FATAL_ERROR "REPORT.md lacks the table or the plots:\n${report}")
endif()
# The paper setting evaluates every run against its co-trained blue side and the rule expert.
if(SETTING STREQUAL "paper")
  if(NOT report MATCHES "Evaluation against blue = its co-trained MADDPG side" OR
     NOT report MATCHES "Evaluation against blue = the rule expert")
    message(FATAL_ERROR "REPORT.md lacks the evaluation against both opponents:\n${report}")
  endif()
  file(GLOB evals "${OUT}/runs/*/eval_maddpg.json")
  list(LENGTH evals n_evals)
  if(n_evals EQUAL 0)
    message(FATAL_ERROR "no eval_maddpg.json under ${OUT}/runs")
  endif()
endif()
file(GLOB pngs "${OUT}/*.png")
list(LENGTH pngs n)
if(n LESS 2)
  message(FATAL_ERROR "expected at least 2 plots, found ${n}")
endif()
# Resume: a second invocation skips every finished run and rewrites the report.
execute_process(COMMAND "${SKYISLE}" experiment "${PLAN}" --setting "${SETTING}" --budget smoke --jobs 2 --out "${OUT}" --resume
                RESULT_VARIABLE rc2 OUTPUT_VARIABLE out2 ERROR_VARIABLE err2)
if(NOT rc2 EQUAL 0 OR out2 MATCHES "training")
  message(FATAL_ERROR "resume did not skip finished runs (rc ${rc2}):\n${out2}${err2}")
endif()
