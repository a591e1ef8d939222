# What each accuracy knob costs in time against what it buys in error, one panel per table.
ACCURACY_OUTPUTS = figure_outputs("accuracy") if ACCURACY_TABLES else []

if ACCURACY_TABLES:

    rule accuracy:
        input:
            tables=ACCURACY_TABLES,
        output:
            report(
                figure_outputs("accuracy"),
                caption="../report/accuracy.rst",
                category="Accuracy vs cost",
            ),
        log:
            log_path("accuracy"),
        benchmark:
            benchmark_path("accuracy")
        localrule: True
        message:
            "Drawing accuracy against cost for every accuracy knob"
        script:
            "../scripts/accuracy_figure.py"
