# Where things go, relative to the working directory (the template's paths group).
data_dir: data             # procedural data sets
output_dir: outputs        # Hydra run folders (training runs, eval logs)
results_dir: results       # suite outputs: tables, figures, paper_vs_ours.md
