-- placeholder: replaced by the help system
return function() print("help is not written yet") end
