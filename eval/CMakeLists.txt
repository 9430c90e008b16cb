# placeholder: eval
