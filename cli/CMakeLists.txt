# placeholder: cli
