# bash completion for granmod (installed by cmake --install as
# share/bash-completion/completions/granmod). The options come from the CLI's own --help, so
# they are always those of the installed version.
_granmod() {
  local cur="${COMP_WORDS[COMP_CWORD]}"
  local subs="generate info prepare run moduli theory study"
  if [ "$COMP_CWORD" -eq 1 ]; then
    mapfile -t COMPREPLY < <(compgen -W "$subs --help --version" -- "$cur")
    return
  fi
  if [[ "$cur" == -* ]]; then
    local opts
    opts=$("${COMP_WORDS[0]}" "${COMP_WORDS[1]}" --help 2>/dev/null |
      grep -oE -- '--[a-z][a-z0-9-]*' | sort -u)
    mapfile -t COMPREPLY < <(compgen -W "$opts" -- "$cur")
  else
    mapfile -t COMPREPLY < <(compgen -f -- "$cur")
  fi
}
complete -o filenames -F _granmod granmod
