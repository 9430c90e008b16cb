# placeholder: bench
