# placeholder: db
