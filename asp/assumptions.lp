% Assumptions: the model's statements made conditional, so that clingo's
% unsatisfiable cores name the statements that conflict (rplanes explain).
% Each statement I of the model (a goal, a comes-before, a part's tool, ...)
% holds when the external hold(I) is true. The driver (rplanes.explain.conflicts) leaves
% every hold(I) free and assumes the ones it asks about; a statement not
% assumed may hold or not, so dropping an assumption only relaxes the task.
% A statement is a restriction: while it holds, its facts hold (stated/2);
% when it is dropped, a relaxed fact may take over (unless/2): a part with no
% particular tool, an arm that is not listed, a table entry that is missing.
%
% Reads:
%   statement(I), stated(I,F), unless(I,F), step(S), step_part(S,X), rank(A,S,R), prec(S1,S2),
%   start(A,J,t)
% Defines:
%   hold(I)            external: statement I of the model holds
%   goal/2, target/2, replacement/2, comes_before/2, part_tool/2, part_bare/1, may_act/3,
%   table/4, dismantle_step/3, reassemble_step/3, script_step/4, unplug_verb/2,
%   plug_verb/2, can_take/2 (resources.lp), stays_off/1, holds_down/2,
%   capacity/2, action_tool/3, action_bare/2, hand_over
%                      the facts of the statements that hold
%   first_only(X)      in first-choice mode only the first arm of part X may act on it
%   waits_for(S2,S1)   step S2 cannot start before step S1 ends, through precedences

#external hold(I) : statement(I).

% Define
% the facts of a statement that holds
goal(G,S)               :- stated(I,goal(G,S)), hold(I).
target(G,U)             :- stated(I,target(G,U)), hold(I).
replacement(G,R)        :- stated(I,replacement(G,R)), hold(I).
comes_before(Y,X)       :- stated(I,comes_before(Y,X)), hold(I).
part_tool(X,K)          :- stated(I,part_tool(X,K)), hold(I).
dismantle_step(X,N,C)   :- stated(I,dismantle_step(X,N,C)), hold(I).
reassemble_step(X,N,C)  :- stated(I,reassemble_step(X,N,C)), hold(I).
script_step(S,N,C,R)    :- stated(I,script_step(S,N,C,R)), hold(I).
first_only(X)           :- stated(I,first_only(X)), hold(I).
stays_off(X)            :- stated(I,stays_off(X)), hold(I).
holds_down(Y,X)         :- stated(I,holds_down(Y,X)), hold(I).
capacity(P,N)           :- stated(I,capacity(P,N)), hold(I).
action_tool(X,C,K)      :- stated(I,action_tool(X,C,K)), hold(I).
action_bare(X,C)        :- stated(I,action_bare(X,C)), hold(I).

% what may take over when a statement is dropped
part_bare(X)            :- unless(I,part_bare(X)), not hold(I).
may_act(X,A,R)          :- unless(I,may_act(X,A,R)), not hold(I).
can_take(A,K)           :- unless(I,can_take(A,K)), not hold(I).
table(X,C,V,W)          :- unless(I,table(X,C,V,W)), not hold(I).
dismantle_step(X,N,C)   :- unless(I,dismantle_step(X,N,C)), not hold(I).
reassemble_step(X,N,C)  :- unless(I,reassemble_step(X,N,C)), not hold(I).
unplug_verb(X,V)        :- unless(I,unplug_verb(X,V)), not hold(I).
plug_verb(X,V)          :- unless(I,plug_verb(X,V)), not hold(I).
hand_over               :- unless(I,hand_over), not hold(I).

waits_for(S2,S1) :- prec(S1,S2).
waits_for(S3,S1) :- waits_for(S3,S2), prec(S1,S2).

% Test
% first-choice mode, part by part (the driver grounds with first_choice=0)
:- step(S), step_part(S,X), first_only(X), not rank(_,S,1).
% implied by the schedule, where a cycle of precedences leaves its steps no start;
% stated here so that the task encodings alone find it
:- waits_for(S,S).

#program step(t).

% Test
:- start(A,S,t), step_part(S,X), first_only(X), rank(A,S,R), R > 1.
