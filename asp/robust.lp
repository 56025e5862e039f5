% Robustness (`rplanes solve --robust`): fewest ticks at which losing an arm leaves
% no safe end (docs/replan.md, Plans that fail well). Two ways a lost arm strands
% the object:
%   - it carries a part: only the arm that picked a part up may set it down (R7,
%     carrying.lp), from the end of its take to the end of its put;
%   - it holds a shared tool that a part half through its list needs: the tool
%     is never in the rack again, so no other arm can finish or undo that part
%     (a part with a step done and a step not begun that the tool does).
% Those are the arm's exposed ticks. The level is above the makespan's
% (makespan.lp, @3): with the horizon at the optimum plus a slack, the search
% trades up to that slack in makespan for fewer exposed ticks
% (rplanes.search.robust); with no slack the makespan is the optimum and this
% ranks right below it.
%
% Reads:
%   carry(S1,S2), carrying(A,S2,t), run(A,J,t), holds(A,K,t), tool(K), step_part(S,X),
%   needs(S,B,K), allowed(B,S), begun(S,t), done(S,t)
% Defines:
%   exposed(A,t)       losing arm A at tick t leaves no safe end

#program step(t).

% Define
% from the end of the take to the start of the put (carrying.lp) ...
exposed(A,t) :- carrying(A,_,t).
% ... and while the put runs: cut by the loss, it never sets the part down
exposed(A,t) :- run(A,S2,t), carry(_,S2).
% a shared tool in hand while a part it works on is half done
exposed(A,t) :- holds(A,K,t), tool(K), step_part(S0,X), done(S0,t),
                step_part(S,X), needs(S,B,K), allowed(B,S), B != A, not begun(S,t-1).

% Optimize
#minimize{ 1@4,A,t : exposed(A,t) }.
