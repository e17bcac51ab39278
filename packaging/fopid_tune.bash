# bash completion for fopid_tune: commands, each command's flags, and the values of the flags
# that take a name from a list, a file or a folder. Installed by `cmake --install` into
# share/bash-completion/completions/; to try it without installing: source packaging/fopid_tune.bash
# tests/cli/cli_docs_test.cpp checks that every command offers exactly the flags of its --help.

_fopid_tune() {
  local cur="${COMP_WORDS[COMP_CWORD]}"
  local prev=""
  ((COMP_CWORD > 0)) && prev="${COMP_WORDS[COMP_CWORD - 1]}"
  local commands="tune simulate plot eval report study analyze export"

  # The command: the first word that is one; none means tune, the default command.
  local command="" i
  for ((i = 1; i < COMP_CWORD; i++)); do
    case "${COMP_WORDS[i]}" in
      tune | simulate | plot | eval | report | study | analyze | export)
        command="${COMP_WORDS[i]}"
        break
        ;;
    esac
  done

  local model="--scenario --robot --substeps --tau-max --criterion --fractional --memory-length
    --block-length --oustaloup-order --band-low --band-high --controller --lookahead --derivative-filter
    --latency --torque-rate-limit --channel-weights --error-cap --uncertainty"
  # A transfer-function plant instead of the robot (docs/plants.md): tune, simulate, analyze.
  local plant="--plant --task --horizon --sample-time"
  local flags
  case "${command:-tune}" in
    tune)
      flags="$model $plant --budget --optimizer --seed --threads --rank-timeout --out --markdown --bounds
        --checkpoint --resume --initial --population --fix --quiet --plot --gnuplot --export --export-header
        --export-memory --require-stable --min-phase-margin --max-sensitivity --probe-horizon --samples --risk --validate --validate-gains --draw-seed --objectives --reference-gains
        --max-torque --max-steady-error --deployable --verdict-thresholds
        --crossover --phase-margin --flat-phase --noise-rejection --disturbance-rejection"
      ;;
    study)
      flags="$model $plant --optimizer --seeds --seed-base --budget --threads --rank-timeout --bounds --initial
        --population --fix --variants --samples --risk --draw-seed --best-known --out --csv --plot --gnuplot --quiet
        --max-sensitivity --require-stable --min-phase-margin"
      ;;
    simulate) flags="$model $plant --gains --out --draws --seed --threads --rank-timeout --verdict-thresholds" ;;
    eval) flags="$model $plant --gains --threads --rank-timeout --samples --risk --seed" ;;
    plot) flags="$model $plant --gains --out --format --gnuplot" ;;
    report) flags="--figures --out --settle" ;;
    analyze) flags="$model $plant --gains --probe-horizon --threads --out --markdown --plot --gnuplot --verdict-thresholds" ;;
    export) flags="$model $plant --gains --format --precision --out --memory" ;;
  esac
  flags="--help $flags"

  # The value of the flag before the cursor.
  case "$prev" in
    --optimizer)
      COMPREPLY=($(compgen -W "ea crs2 isres esch neldermead sbplx cmaes xnes pso sade de1220 gaco nsga2 random all every" -- "$cur"))
      return
      ;;
    --variants)
      COMPREPLY=($(compgen -W "fopid pid pd_b pi_a 'pid;fopid;pd_b;pi_a'" -- "$cur"))
      return
      ;;
    --criterion)
      COMPREPLY=($(compgen -W "iae ise itae itse" -- "$cur"))
      return
      ;;
    --objectives)
      COMPREPLY=($(compgen -W "iae,effort ise,effort itae,effort itse,effort" -- "$cur"))
      return
      ;;
    --fractional)
      COMPREPLY=($(compgen -W "gl gl_short gl_blocked gl_fft oustaloup" -- "$cur"))
      return
      ;;
    --controller)
      COMPREPLY=($(compgen -W "paper offset_point" -- "$cur"))
      return
      ;;
    --task)
      COMPREPLY=($(compgen -W "setpoint load both" -- "$cur"))
      return
      ;;
    --format)
      case "$command" in
        export) COMPREPLY=($(compgen -W "json c" -- "$cur")) ;;
        *) COMPREPLY=($(compgen -W "png svg png,svg" -- "$cur")) ;;
      esac
      return
      ;;
    --precision)
      COMPREPLY=($(compgen -W "double float" -- "$cur"))
      return
      ;;
    --verdict-thresholds)  # the names, each to be followed by its value (docs/deploying.md)
      compopt -o nospace 2>/dev/null
      COMPREPLY=($(compgen -W "bound_margin= torque_limit_N_m= saturated_fraction= phase_margin_deg= sensitivity=
        probe_horizon_s= settle_time_s= steady_error_m= integral_time_s= worst_draw_ratio= diverged_fraction=" -- "$cur"))
      return
      ;;
    --risk)
      COMPREPLY=($(compgen -W "mean cvar:0.9 worst" -- "$cur"))
      return
      ;;
    --uncertainty)
      compopt -o filenames 2>/dev/null
      COMPREPLY=($(compgen -W "default none" -- "$cur") $(compgen -f -X '!*.json' -- "$cur") $(compgen -d -- "$cur"))
      return
      ;;
    --scenario)
      compopt -o filenames 2>/dev/null
      COMPREPLY=($(compgen -W "all circle s_shape lemniscate line line_disturbed" -- "$cur")
        $(compgen -f -X '!*.json' -- "$cur") $(compgen -d -- "$cur"))
      return
      ;;
    --gains | --initial)
      compopt -o filenames 2>/dev/null
      COMPREPLY=($(compgen -W "paper initial" -- "$cur") $(compgen -f -- "$cur"))
      return
      ;;
    --robot | --resume | --markdown | --checkpoint | --export | --export-header | --csv | --validate-gains | --reference-gains)
      compopt -o filenames 2>/dev/null
      COMPREPLY=($(compgen -f -- "$cur"))
      return
      ;;
    --out)
      compopt -o filenames 2>/dev/null
      case "$command" in
        simulate | plot) COMPREPLY=($(compgen -d -- "$cur")) ;;  # a folder
        *) COMPREPLY=($(compgen -f -- "$cur")) ;;
      esac
      return
      ;;
    --plot | --figures)
      compopt -o filenames 2>/dev/null
      COMPREPLY=($(compgen -d -- "$cur"))
      return
      ;;
    --gnuplot)
      compopt -o filenames 2>/dev/null
      COMPREPLY=($(compgen -c -- "$cur") $(compgen -f -- "$cur"))
      return
      ;;
    --budget | --seed | --threads | --population | --bounds | --substeps | --tau-max | \
      --memory-length | --block-length | --oustaloup-order | --band-low | --band-high | \
      --error-cap | --export-memory | --settle | --seeds | --seed-base | --fix | --best-known | \
      --lookahead | --probe-horizon | --min-phase-margin | --max-sensitivity | --rank-timeout | --samples | --validate | --draws | --draw-seed | \
      --derivative-filter | --latency | --torque-rate-limit | --channel-weights | --memory | --max-torque | \
      --max-steady-error | --crossover | --phase-margin | --noise-rejection | --disturbance-rejection)
      return  # a number or a list typed by hand
      ;;
  esac

  if [[ "$cur" == -* ]]; then
    ((COMP_CWORD == 1)) && flags="$flags --version"
    COMPREPLY=($(compgen -W "$flags" -- "$cur"))
  elif ((COMP_CWORD == 1)); then  # a command comes first, or none (tune)
    COMPREPLY=($(compgen -W "$commands" -- "$cur"))
  elif [[ "$command" == plot || "$command" == report || "$command" == export ]]; then
    compopt -o filenames 2>/dev/null  # their result (or gains) files
    COMPREPLY=($(compgen -f -X '!*.json' -- "$cur") $(compgen -d -- "$cur"))
  fi
}

complete -F _fopid_tune fopid_tune
