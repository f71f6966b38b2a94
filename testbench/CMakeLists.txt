# halfdr::testbench: what scores the pipeline and shows the scores, never needed beside the
# robot: the ground truth's interface, metrics, baselines, gates, the stereo importer (eval)
# the pictures (display) and the HTML report with its charts (report). Depends on the pipeline, never the other way round.
add_subdirectory(eval)
add_subdirectory(display)
add_subdirectory(report)
halfdr_umbrella(testbench halfdr_eval halfdr_display halfdr_report)
