# bash completion for devre: the subcommands and each one's options are read from `devre --help`
# and `devre SUBCOMMAND --help`, so the completion never lags the executable; file names otherwise.
# Installed as PREFIX/share/bash-completion/completions/devre (by the package and cmake --install).
_devre() {
  local cur=${COMP_WORDS[COMP_CWORD]} sub="" i
  for ((i = 1; i < COMP_CWORD; i++)); do
    case ${COMP_WORDS[i]} in -*) ;; *) sub=${COMP_WORDS[i]}; break ;; esac
  done
  local words
  if [ -z "$sub" ]; then
    if [[ $cur == -* ]]; then
      words=$(devre --help 2>/dev/null | sed '/^Subcommands:/,$d' | grep -oE -- '--[a-z][a-z0-9-]*')
    else
      words=$(devre --help 2>/dev/null | sed -n '/^Subcommands:/,$p' | awk 'NR > 1 && /^  [a-z]/ {print $1}')
    fi
  elif [[ $cur == -* ]]; then
    words=$(devre "$sub" --help 2>/dev/null | grep -oE -- '--[a-z][a-z0-9-]*' | sort -u)
  else
    mapfile -t COMPREPLY < <(compgen -f -- "$cur")
    return
  fi
  mapfile -t COMPREPLY < <(compgen -W "$words" -- "$cur")
}
complete -o filenames -o bashdefault -F _devre devre
