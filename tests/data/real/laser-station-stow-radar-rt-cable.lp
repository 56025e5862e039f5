% arm(A,R): A is the R-th arm of the robot
arm("left-arm",2).
arm("right-arm",1).

% bare_tool(A,K): K is arm A's bare tool (its empty gripper)
bare_tool("left-arm","null-tool-2").
bare_tool("right-arm","null-tool-1").

% tool(K): K is a shared tool kept in the tool rack
tool("screwdriver").

% tool_rack(P): tools are exchanged at place P
tool_rack("toolbox").

% init_at(A,P): at the start arm A is at place P
init_at("left-arm","home").
init_at("right-arm","home").

% init_holds(A,K): at the start arm A holds tool K
init_holds("left-arm","null-tool-2").
init_holds("right-arm","null-tool-1").

% init_status(X,S): at the start part X is attached, loose or stowed
init_status("blanket",attached).
init_status("comm-antenna",attached).
init_status("comm-antenna-cable",attached).
init_status("comm-receiver-transmitter",attached).
init_status("door1",attached).
init_status("new-antenna",stowed).
init_status("new-blanket",stowed).
init_status("new-cable",stowed).
init_status("new-door",stowed).
init_status("new-receiver-transmitter",stowed).
init_status("new-screw",stowed).
init_status("radar-antenna",attached).
init_status("radar-antenna-cable",attached).
init_status("radar-power-cable",attached).
init_status("radar-receiver-transmitter",attached).
init_status("radar-rt-cable",attached).
init_status("screw1",attached).
init_status("screw2",attached).

% init_stored(X,P): at the start stowed part X is stored at place P
init_stored("new-antenna","rack").
init_stored("new-blanket","rack").
init_stored("new-cable","toolbox").
init_stored("new-door","rack").
init_stored("new-receiver-transmitter","rack").
init_stored("new-screw","tool-box").

% init_plugged(X,K): at the start part X is plugged into K
init_plugged("comm-antenna-cable","comm-antenna").
init_plugged("comm-antenna-cable","comm-receiver-transmitter").
init_plugged("radar-antenna-cable","radar-antenna").
init_plugged("radar-antenna-cable","radar-receiver-transmitter").
init_plugged("radar-power-cable","radar-receiver-transmitter").
init_plugged("radar-rt-cable","comm-receiver-transmitter").
init_plugged("radar-rt-cable","radar-receiver-transmitter").

% unit(U): U is a component unit of the object
unit("blanket").
unit("comm-antenna").
unit("comm-antenna-cable").
unit("comm-receiver-transmitter").
unit("door1").
unit("radar-antenna").
unit("radar-antenna-cable").
unit("radar-power-cable").
unit("radar-receiver-transmitter").
unit("radar-rt-cable").
unit("screw1").
unit("screw2").

% spare(X): X is a replacement unit in storage
spare("new-antenna").
spare("new-blanket").
spare("new-cable").
spare("new-door").
spare("new-receiver-transmitter").
spare("new-screw").

% family(X,F): part X belongs to family F
family("blanket","blanket").
family("comm-antenna","antenna").
family("comm-antenna-cable","cable").
family("comm-receiver-transmitter","receiver-transmitter").
family("door1","door").
family("new-antenna","antenna").
family("new-blanket","blanket").
family("new-cable","cable").
family("new-door","door").
family("new-receiver-transmitter","receiver-transmitter").
family("new-screw","screw").
family("radar-antenna","antenna").
family("radar-antenna-cable","cable").
family("radar-power-cable","cable").
family("radar-receiver-transmitter","receiver-transmitter").
family("radar-rt-cable","cable").
family("screw1","screw").
family("screw2","screw").

% comes_before(Y,X): Y must be out of the way before X can be reached
comes_before("blanket","radar-antenna-cable").
comes_before("blanket","radar-power-cable").
comes_before("blanket","radar-receiver-transmitter").
comes_before("blanket","radar-rt-cable").
comes_before("comm-antenna-cable","comm-antenna").
comes_before("comm-antenna-cable","comm-receiver-transmitter").
comes_before("comm-receiver-transmitter","comm-antenna").
comes_before("comm-receiver-transmitter","radar-antenna").
comes_before("door1","blanket").
comes_before("radar-antenna-cable","comm-receiver-transmitter").
comes_before("radar-antenna-cable","radar-antenna").
comes_before("radar-antenna-cable","radar-power-cable").
comes_before("radar-antenna-cable","radar-receiver-transmitter").
comes_before("radar-power-cable","comm-antenna-cable").
comes_before("radar-power-cable","comm-receiver-transmitter").
comes_before("radar-power-cable","radar-receiver-transmitter").
comes_before("radar-receiver-transmitter","comm-receiver-transmitter").
comes_before("radar-receiver-transmitter","radar-antenna").
comes_before("radar-rt-cable","comm-receiver-transmitter").
comes_before("radar-rt-cable","radar-power-cable").
comes_before("radar-rt-cable","radar-receiver-transmitter").
comes_before("screw1","door1").
comes_before("screw2","door1").

% connects(X,K): unit X is plugged into unit K at place K
connects("comm-antenna-cable","comm-antenna").
connects("comm-antenna-cable","comm-receiver-transmitter").
connects("radar-antenna-cable","radar-antenna").
connects("radar-antenna-cable","radar-receiver-transmitter").
connects("radar-power-cable","radar-receiver-transmitter").
connects("radar-rt-cable","comm-receiver-transmitter").
connects("radar-rt-cable","radar-receiver-transmitter").

% may_act(X,A,R): arm A may act on part X, as its R-th choice
may_act("blanket","left-arm",2).
may_act("blanket","right-arm",1).
may_act("comm-antenna","left-arm",1).
may_act("comm-antenna","right-arm",2).
may_act("comm-antenna-cable","left-arm",1).
may_act("comm-antenna-cable","right-arm",2).
may_act("comm-receiver-transmitter","left-arm",2).
may_act("comm-receiver-transmitter","right-arm",1).
may_act("door1","left-arm",2).
may_act("door1","right-arm",1).
may_act("new-antenna","left-arm",1).
may_act("new-antenna","right-arm",2).
may_act("new-blanket","left-arm",2).
may_act("new-blanket","right-arm",1).
may_act("new-cable","left-arm",1).
may_act("new-cable","right-arm",2).
may_act("new-door","left-arm",2).
may_act("new-door","right-arm",1).
may_act("new-receiver-transmitter","left-arm",2).
may_act("new-receiver-transmitter","right-arm",1).
may_act("new-screw","left-arm",2).
may_act("new-screw","right-arm",1).
may_act("radar-antenna","left-arm",1).
may_act("radar-antenna","right-arm",2).
may_act("radar-antenna-cable","left-arm",1).
may_act("radar-antenna-cable","right-arm",2).
may_act("radar-power-cable","left-arm",1).
may_act("radar-power-cable","right-arm",2).
may_act("radar-receiver-transmitter","left-arm",2).
may_act("radar-receiver-transmitter","right-arm",1).
may_act("radar-rt-cable","left-arm",1).
may_act("radar-rt-cable","right-arm",2).
may_act("screw1","left-arm",2).
may_act("screw1","right-arm",1).
may_act("screw2","left-arm",2).
may_act("screw2","right-arm",1).

% part_tool(X,K): every action on part X needs tool K
part_tool("comm-receiver-transmitter","screwdriver").
part_tool("new-receiver-transmitter","screwdriver").
part_tool("new-screw","screwdriver").
part_tool("radar-receiver-transmitter","screwdriver").
part_tool("screw1","screwdriver").
part_tool("screw2","screwdriver").

% part_bare(X): every action on part X needs the acting arm's bare tool
part_bare("blanket").
part_bare("comm-antenna").
part_bare("comm-antenna-cable").
part_bare("door1").
part_bare("new-antenna").
part_bare("new-blanket").
part_bare("new-cable").
part_bare("new-door").
part_bare("radar-antenna").
part_bare("radar-antenna-cable").
part_bare("radar-power-cable").
part_bare("radar-rt-cable").

% table(X,C,V,W): part X does abstract action C with verb V, to location W
table("blanket",adjust_in,"tuck-in","satellite").
table("blanket",adjust_out,"pull-back","satellite").
table("blanket",attach,"replace","satellite").
table("blanket",detach,"remove","freespace").
table("blanket",remove,"remove","freespace").
table("blanket",replace,"replace","satellite").
table("blanket",stow,"slide-in","tool-box").
table("blanket",unstow,"slide-out","freespace").
table("comm-antenna",adjust_in,"tilt-in","inboard").
table("comm-antenna",adjust_out,"tilt-out","outboard").
table("comm-antenna",attach,"clip","satellite").
table("comm-antenna",detach,"unclip","freespace").
table("comm-antenna",remove,"unclip","freespace").
table("comm-antenna",replace,"clip","satellite").
table("comm-antenna",stow,"stow","rack").
table("comm-antenna",unstow,"unstow","freespace").
table("comm-antenna-cable",attach,"attach","satellite").
table("comm-antenna-cable",detach,"detach","freespace").
table("comm-antenna-cable",remove,"detach","freespace").
table("comm-antenna-cable",replace,"plug-in","satellite").
table("comm-antenna-cable",stow,"fold","tool-box").
table("comm-antenna-cable",unstow,"slide-out","freespace").
table("comm-receiver-transmitter",adjust_in,"tighten","satellite").
table("comm-receiver-transmitter",adjust_out,"loosen","satellite").
table("comm-receiver-transmitter",attach,"fasten","satellite").
table("comm-receiver-transmitter",detach,"unfasten","freespace").
table("comm-receiver-transmitter",remove,"unfasten","freespace").
table("comm-receiver-transmitter",replace,"fasten","satellite").
table("comm-receiver-transmitter",stow,"slide-in","rack").
table("comm-receiver-transmitter",unstow,"slide-out","freespace").
table("door1",adjust_in,"close","closed").
table("door1",adjust_out,"open","opened").
table("door1",attach,"close","laser-station").
table("door1",detach,"open","laser-station").
table("door1",remove,"detach","rack").
table("door1",replace,"attach","laser-station").
table("door1",stow,"stow","rack").
table("door1",unstow,"unstow","freespace").
table("new-antenna",adjust_in,"tilt-in","inboard").
table("new-antenna",adjust_out,"tilt-out","outboard").
table("new-antenna",attach,"clip","satellite").
table("new-antenna",detach,"unclip","freespace").
table("new-antenna",remove,"unclip","freespace").
table("new-antenna",replace,"clip","satellite").
table("new-antenna",stow,"stow","rack").
table("new-antenna",unstow,"unstow","freespace").
table("new-blanket",adjust_in,"tuck-in","satellite").
table("new-blanket",adjust_out,"pull-back","satellite").
table("new-blanket",attach,"replace","satellite").
table("new-blanket",detach,"remove","freespace").
table("new-blanket",remove,"remove","freespace").
table("new-blanket",replace,"replace","satellite").
table("new-blanket",stow,"slide-in","tool-box").
table("new-blanket",unstow,"slide-out","freespace").
table("new-cable",attach,"attach","satellite").
table("new-cable",detach,"detach","freespace").
table("new-cable",remove,"slide-out","satellite").
table("new-cable",replace,"plug-in","satellite").
table("new-cable",stow,"fold","tool-box").
table("new-cable",unstow,"slide-out","freespace").
table("new-door",adjust_in,"push","rack").
table("new-door",adjust_out,"pull","rack").
table("new-door",attach,"close","laser-station").
table("new-door",detach,"open","laser-station").
table("new-door",remove,"detach","satellite").
table("new-door",replace,"attach","satellite").
table("new-door",stow,"stow","rack").
table("new-door",unstow,"unstow","freespace").
table("new-receiver-transmitter",adjust_in,"tighten","satellite").
table("new-receiver-transmitter",adjust_out,"loosen","satellite").
table("new-receiver-transmitter",attach,"fasten","satellite").
table("new-receiver-transmitter",detach,"unfasten","freespace").
table("new-receiver-transmitter",remove,"unfasten","freespace").
table("new-receiver-transmitter",replace,"fasten","satellite").
table("new-receiver-transmitter",stow,"slide-in","rack").
table("new-receiver-transmitter",unstow,"slide-out","freespace").
table("new-screw",adjust_in,"screw","inset").
table("new-screw",adjust_out,"unscrew","outset").
table("new-screw",attach,"screw","inset").
table("new-screw",detach,"unscrew","outset").
table("new-screw",remove,"unscrew","toolbox").
table("new-screw",replace,"screw","inset").
table("new-screw",stow,"slide-in","tool-box").
table("new-screw",unstow,"slide-out","freespace").
table("radar-antenna",adjust_in,"tilt-in","inboard").
table("radar-antenna",adjust_out,"tilt-out","outboard").
table("radar-antenna",attach,"clip","satellite").
table("radar-antenna",detach,"unclip","freespace").
table("radar-antenna",remove,"unclip","freespace").
table("radar-antenna",replace,"clip","satellite").
table("radar-antenna",stow,"stow","rack").
table("radar-antenna",unstow,"unstow","freespace").
table("radar-antenna-cable",attach,"attach","satellite").
table("radar-antenna-cable",detach,"detach","freespace").
table("radar-antenna-cable",remove,"detach","freespace").
table("radar-antenna-cable",replace,"plug-in","satellite").
table("radar-antenna-cable",stow,"fold","tool-box").
table("radar-antenna-cable",unstow,"slide-out","freespace").
table("radar-power-cable",attach,"attach","satellite").
table("radar-power-cable",detach,"detach","freespace").
table("radar-power-cable",remove,"detach","freespace").
table("radar-power-cable",replace,"plug-in","satellite").
table("radar-power-cable",stow,"fold","tool-box").
table("radar-power-cable",unstow,"slide-out","freespace").
table("radar-receiver-transmitter",adjust_in,"tighten","satellite").
table("radar-receiver-transmitter",adjust_out,"loosen","satellite").
table("radar-receiver-transmitter",attach,"fasten","satellite").
table("radar-receiver-transmitter",detach,"unfasten","freespace").
table("radar-receiver-transmitter",remove,"unfasten","freespace").
table("radar-receiver-transmitter",replace,"fasten","satellite").
table("radar-receiver-transmitter",stow,"slide-in","rack").
table("radar-receiver-transmitter",unstow,"slide-out","freespace").
table("radar-rt-cable",attach,"attach","satellite").
table("radar-rt-cable",detach,"detach","freespace").
table("radar-rt-cable",remove,"detach","freespace").
table("radar-rt-cable",replace,"plug-in","satellite").
table("radar-rt-cable",stow,"fold","tool-box").
table("radar-rt-cable",unstow,"slide-out","freespace").
table("screw1",adjust_in,"screw","inset").
table("screw1",adjust_out,"unscrew","outset").
table("screw1",attach,"screw","inset").
table("screw1",detach,"unscrew","outset").
table("screw1",remove,"unscrew","toolbox").
table("screw1",replace,"screw","inset").
table("screw1",stow,"slide-in","tool-box").
table("screw1",unstow,"slide-out","freespace").
table("screw2",adjust_in,"screw","inset").
table("screw2",adjust_out,"unscrew","outset").
table("screw2",attach,"screw","inset").
table("screw2",detach,"unscrew","outset").
table("screw2",remove,"unscrew","toolbox").
table("screw2",replace,"screw","inset").
table("screw2",stow,"slide-in","tool-box").
table("screw2",unstow,"slide-out","freespace").

% dismantle_step(X,I,C): the I-th action taking X out of the way
dismantle_step("blanket",1,remove).
dismantle_step("blanket",2,stow).
dismantle_step("comm-antenna",1,detach).
dismantle_step("comm-antenna",2,stow).
dismantle_step("comm-antenna-cable",1,detach).
dismantle_step("comm-antenna-cable",2,stow).
dismantle_step("comm-receiver-transmitter",1,detach).
dismantle_step("comm-receiver-transmitter",2,stow).
dismantle_step("door1",1,detach).
dismantle_step("new-antenna",1,detach).
dismantle_step("new-antenna",2,stow).
dismantle_step("new-blanket",1,remove).
dismantle_step("new-blanket",2,stow).
dismantle_step("new-cable",1,detach).
dismantle_step("new-cable",2,stow).
dismantle_step("new-door",1,detach).
dismantle_step("new-receiver-transmitter",1,detach).
dismantle_step("new-receiver-transmitter",2,stow).
dismantle_step("new-screw",1,detach).
dismantle_step("new-screw",2,stow).
dismantle_step("radar-antenna",1,detach).
dismantle_step("radar-antenna",2,stow).
dismantle_step("radar-antenna-cable",1,detach).
dismantle_step("radar-antenna-cable",2,stow).
dismantle_step("radar-power-cable",1,detach).
dismantle_step("radar-power-cable",2,stow).
dismantle_step("radar-receiver-transmitter",1,detach).
dismantle_step("radar-receiver-transmitter",2,stow).
dismantle_step("radar-rt-cable",1,detach).
dismantle_step("radar-rt-cable",2,stow).
dismantle_step("screw1",1,detach).
dismantle_step("screw1",2,stow).
dismantle_step("screw2",1,detach).
dismantle_step("screw2",2,stow).

% reassemble_step(X,I,C): the I-th action putting X back
reassemble_step("blanket",1,unstow).
reassemble_step("blanket",2,replace).
reassemble_step("comm-antenna",1,unstow).
reassemble_step("comm-antenna",2,attach).
reassemble_step("comm-antenna-cable",1,unstow).
reassemble_step("comm-antenna-cable",2,attach).
reassemble_step("comm-receiver-transmitter",1,unstow).
reassemble_step("comm-receiver-transmitter",2,attach).
reassemble_step("door1",1,attach).
reassemble_step("new-antenna",1,unstow).
reassemble_step("new-antenna",2,attach).
reassemble_step("new-blanket",1,unstow).
reassemble_step("new-blanket",2,replace).
reassemble_step("new-cable",1,unstow).
reassemble_step("new-cable",2,attach).
reassemble_step("new-door",1,attach).
reassemble_step("new-receiver-transmitter",1,unstow).
reassemble_step("new-receiver-transmitter",2,attach).
reassemble_step("new-screw",1,unstow).
reassemble_step("new-screw",2,attach).
reassemble_step("radar-antenna",1,unstow).
reassemble_step("radar-antenna",2,attach).
reassemble_step("radar-antenna-cable",1,unstow).
reassemble_step("radar-antenna-cable",2,attach).
reassemble_step("radar-power-cable",1,unstow).
reassemble_step("radar-power-cable",2,attach).
reassemble_step("radar-receiver-transmitter",1,unstow).
reassemble_step("radar-receiver-transmitter",2,attach).
reassemble_step("radar-rt-cable",1,unstow).
reassemble_step("radar-rt-cable",2,attach).
reassemble_step("screw1",1,unstow).
reassemble_step("screw1",2,attach).
reassemble_step("screw2",1,unstow).
reassemble_step("screw2",2,attach).

% unplug_verb(X,V): part X is unplugged with verb V
unplug_verb("comm-antenna-cable","unplug").
unplug_verb("new-cable","unplug").
unplug_verb("radar-antenna-cable","unplug").
unplug_verb("radar-power-cable","unplug").
unplug_verb("radar-rt-cable","unplug").

% plug_verb(X,V): part X is plugged in with verb V
plug_verb("comm-antenna-cable","plug-in").
plug_verb("new-cable","plug-in").
plug_verb("radar-antenna-cable","plug-in").
plug_verb("radar-power-cable","plug-in").
plug_verb("radar-rt-cable","plug-in").

% goal(G,S): goal number G runs script S
goal(1,"stow").

% target(G,U): goal G acts on unit U
target(1,"radar-rt-cable").

% script_step(S,I,C,R): the I-th step of script S does C on role R
script_step("stow",1,remove,target).
script_step("stow",2,stow,target).
